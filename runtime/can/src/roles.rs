//! Where in a layout each quantity travels: which message and signal carries joint angle
//! k, the force set-point of cylinder k, the axis enable, … The PC and the machine node
//! fill and read frames through this, for any layout the validator accepts with the
//! cylinder loops on the machine (the PC sends set-points, the axis controllers report).

use excavator_control::axis::Setpoint;
use excavator_ir::ir::{CanLayout, Direction, Joint, SignalKind};

/// A signal's place: (message index, signal index).
pub type Slot = (usize, usize);

/// The four set-point signals of one cylinder.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SetpointSlots {
    pub position: Slot,
    pub velocity: Slot,
    pub acceleration: Slot,
    pub force: Slot,
}

impl SetpointSlots {
    /// Which field of a [`Setpoint`] `slot` carries (see [`setpoint_fields`]).
    pub fn field(&self, slot: Slot) -> Option<usize> {
        [self.position, self.velocity, self.acceleration, self.force].iter().position(|s| *s == slot)
    }
}

/// A set-point's fields in the order of [`SetpointSlots::field`].
pub fn setpoint_fields(s: &mut Setpoint) -> [&mut f64; 4] {
    [&mut s.position, &mut s.velocity, &mut s.acceleration, &mut s.force]
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Roles {
    pub joint_angle: [Slot; 3],
    pub ram_force: [Slot; 3],
    pub piston_velocity: [Slot; 3],
    pub setpoints: [SetpointSlots; 3],
    pub enable: Slot,
    pub emergency_stop: Option<Slot>,
    /// Messages the machine sends and the PC must hear (its watchdog's sensors).
    pub sensor_messages: Vec<usize>,
    /// Messages the PC sends.
    pub command_messages: Vec<usize>,
}

impl Roles {
    /// The roles of `layout`, or what it lacks for a PC that sends set-points.
    pub fn new(layout: &CanLayout) -> Result<Roles, Vec<String>> {
        let find = |kind: SignalKind| -> Option<Slot> {
            layout
                .messages
                .iter()
                .enumerate()
                .find_map(|(m, msg)| msg.signals.iter().position(|s| s.kind == kind).map(|s| (m, s)))
        };
        let mut missing = Vec::new();
        let mut need = |kind: SignalKind| -> Slot {
            find(kind).unwrap_or_else(|| {
                missing.push(kind.spec_name());
                (usize::MAX, usize::MAX)
            })
        };
        let per = |need: &mut dyn FnMut(SignalKind) -> Slot, f: fn(Joint) -> SignalKind| Joint::ALL.map(|j| need(f(j)));
        let joint_angle = per(&mut need, SignalKind::JointAngle);
        let ram_force = per(&mut need, SignalKind::RamForce);
        let piston_velocity = per(&mut need, SignalKind::PistonVelocity);
        let setpoints = Joint::ALL.map(|j| SetpointSlots {
            position: need(SignalKind::PositionSetpoint(j)),
            velocity: need(SignalKind::VelocitySetpoint(j)),
            acceleration: need(SignalKind::AccelerationSetpoint(j)),
            force: need(SignalKind::ForceSetpoint(j)),
        });
        let enable = need(SignalKind::AxisEnable);
        let mut problems: Vec<String> = missing
            .iter()
            .map(|k| {
                format!("no signal carries {k} (this runtime sends set-points to axis controllers on the machine)")
            })
            .collect();
        for m in &layout.messages {
            for s in &m.signals {
                if let SignalKind::ValveVoltage(_) = s.kind {
                    problems.push(format!(
                        "{}.{} carries valve voltages: this runtime runs the cylinder loops on the machine and sends set-points",
                        m.name, s.name
                    ));
                }
            }
        }
        if !problems.is_empty() {
            return Err(problems);
        }
        let of = |d: Direction| {
            layout.messages.iter().enumerate().filter(|(_, m)| m.direction == d).map(|(i, _)| i).collect()
        };
        Ok(Roles {
            joint_angle,
            ram_force,
            piston_velocity,
            setpoints,
            enable,
            emergency_stop: find(SignalKind::EmergencyStop),
            sensor_messages: of(Direction::Sensor),
            command_messages: of(Direction::Command),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pc05() -> excavator_spec::MachineSpec {
        let text = include_str!("../../../machine-specs/pc05.yaml");
        let source = excavator_spec::SourceFile::in_memory("pc05.yaml", "pc05.yaml", text);
        excavator_spec::load_source(source).unwrap_or_else(|d| panic!("{d}")).spec
    }

    #[test]
    fn the_pc05_layout_has_every_role() {
        let spec = pc05();
        let r = Roles::new(&spec.can).unwrap();
        let name = |(m, s): Slot| format!("{}.{}", spec.can.messages[m].name, spec.can.messages[m].signals[s].name);
        assert_eq!(name(r.joint_angle[1]), "arm_status.arm_angle");
        assert_eq!(name(r.setpoints[2].force), "bucket_setpoint.bucket_force_setpoint");
        assert_eq!(name(r.enable), "axis_command.enable");
        assert_eq!(r.emergency_stop.map(name).as_deref(), Some("emergency_stop.stop"));
        assert_eq!(r.sensor_messages.len(), 5);
        assert_eq!(r.command_messages.len(), 4);
    }

    #[test]
    fn a_layout_without_set_points_is_refused_with_reasons() {
        let mut layout = pc05().can;
        layout.messages.retain(|m| m.name != "arm_setpoint");
        let problems = Roles::new(&layout).unwrap_err();
        assert_eq!(problems.len(), 4, "{problems:?}");
        assert!(problems[0].contains("position_setpoint.arm"), "{problems:?}");
    }
}
