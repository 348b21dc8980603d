//! The linkage as a URDF, so that RViz, Pinocchio or MuJoCo load exactly the rigid-body
//! model the project uses: the same joint zero pose and axis signs, inertias at the centre
//! of mass, the tip as a fixed frame `bucket_tip`.
//!
//! The planar model has only the pitch moment of inertia; the URDF gets I_xx = I_zz = I_yy
//! for the out-of-plane moments (physical, and irrelevant to motion in the plane).

use std::fmt::Write;

use excavator_spec::MachineSpec;
use excavator_spec::ir::Joint;

/// The largest joint torque and speed a cylinder can give, for the URDF's <limit>.
fn effort_and_velocity(spec: &MachineSpec, joint: Joint, max_arm: f64, min_arm: f64) -> (f64, f64) {
    let c = &spec.cylinders[joint.index()];
    let h = &spec.hydraulics;
    let force = c.head_area() * h.supply_pressure;
    let flow = c.valve.flow_gain * c.valve.voltage_max * (h.supply_pressure - h.tank_pressure).max(0.0).sqrt();
    (force * max_arm, if min_arm > 0.0 { flow / c.annulus_area() / min_arm } else { 0.0 })
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The URDF text. `arms` are the smallest and largest moment arm of each cylinder over
/// its range (from the kinematic checks), for the effort and velocity limits.
pub fn urdf(spec: &MachineSpec, arms: &[(f64, f64); 3]) -> String {
    let l = &spec.linkage;
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        s,
        "<!-- The linkage of machine {}, written by `excavator urdf`. Planar in x-z; positive joint angles turn \
         counterclockwise seen from the machine's left side (axis 0 -1 0 for axis +1). Out-of-plane moments of inertia \
         are set to the pitch moment. -->",
        xml_escape(&spec.name)
    );
    let _ = writeln!(s, "<robot name=\"{}\">", xml_escape(&spec.name));
    let _ = writeln!(s, "  <link name=\"{}\"/>", xml_escape(&l.body_names[0]));
    for j in Joint::ALL {
        let k = &l.links[j.index()];
        let i = k.pitch_inertia;
        let _ = writeln!(s, "  <link name=\"{}\">", xml_escape(&l.body_names[j.index() + 1]));
        let _ = writeln!(s, "    <inertial>");
        let _ = writeln!(s, "      <origin xyz=\"{} 0 {}\" rpy=\"0 0 0\"/>", k.centre_of_mass[0], k.centre_of_mass[1]);
        let _ = writeln!(s, "      <mass value=\"{}\"/>", k.mass);
        let _ = writeln!(s, "      <inertia ixx=\"{i}\" ixy=\"0\" ixz=\"0\" iyy=\"{i}\" iyz=\"0\" izz=\"{i}\"/>");
        let _ = writeln!(s, "    </inertial>");
        let _ = writeln!(s, "  </link>");
    }
    let _ = writeln!(s, "  <link name=\"bucket_tip\"/>");
    for j in Joint::ALL {
        let g = &l.joints[j.index()];
        let name = &l.joint_names[j.index()];
        let name = if l.body_names.contains(name) { format!("{name}_joint") } else { name.clone() };
        let (effort, velocity) = effort_and_velocity(spec, j, arms[j.index()].1, arms[j.index()].0);
        let _ = writeln!(s, "  <joint name=\"{}\" type=\"revolute\">", xml_escape(&name));
        // A URDF pitch p turns x towards −z, i.e. by −p in our counterclockwise sense.
        let _ = writeln!(s, "    <origin xyz=\"{} 0 {}\" rpy=\"0 {} 0\"/>", g.origin[0], g.origin[1], -g.angle_offset);
        let _ = writeln!(s, "    <parent link=\"{}\"/>", xml_escape(&l.body_names[j.index()]));
        let _ = writeln!(s, "    <child link=\"{}\"/>", xml_escape(&l.body_names[j.index() + 1]));
        let _ = writeln!(s, "    <axis xyz=\"0 {} 0\"/>", -g.axis_sign);
        let _ = writeln!(
            s,
            "    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>",
            g.lower, g.upper, effort, velocity
        );
        let _ = writeln!(s, "  </joint>");
    }
    let _ = writeln!(s, "  <joint name=\"bucket_tip_joint\" type=\"fixed\">");
    let _ = writeln!(s, "    <origin xyz=\"{} 0 {}\" rpy=\"0 0 0\"/>", l.tip[0], l.tip[1]);
    let _ = writeln!(s, "    <parent link=\"{}\"/>", xml_escape(&l.body_names[3]));
    let _ = writeln!(s, "    <child link=\"bucket_tip\"/>");
    let _ = writeln!(s, "  </joint>");
    let _ = writeln!(s, "</robot>");
    s
}
