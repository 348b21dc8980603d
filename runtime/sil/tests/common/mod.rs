//! What several tests start from: the PC05's PC and machine nodes for the default digging
//! scenario, built by hand (as `sil::run` builds them) so that a test can drive them.

use excavator_can::pc::{AnyLaw, PcConfig, PcNode};
use excavator_model::ReferenceModel;
use excavator_sil::builtin::{Pc05Codec, pc05_codec, pc05_spec};
use excavator_sil::machine::MachineNode;
use excavator_sim::scenario::{Scenario, prepare};
use excavator_sim::tasks::Task;

pub type Pc = PcNode<pc05::Pc05, Pc05Codec>;
pub type Machine = MachineNode<ReferenceModel, pc05::Pc05, Pc05Codec>;

pub fn nodes() -> (Pc, Machine, Task) {
    let spec = pc05_spec().unwrap().spec;
    let scenario = Scenario::default();
    let p = prepare(&pc05::Pc05, &spec, &scenario).unwrap();
    let codec = pc05_codec(&spec.can).unwrap();
    let law = AnyLaw::new(scenario.controller, &p.gains).unwrap();
    let pc = PcNode::new(pc05::Pc05, law, &p.gains, codec.clone(), PcConfig::default()).unwrap();
    let machine =
        MachineNode::new(p.plant, scenario.sensors, 1, pc05::Pc05, &p.gains, codec, 5, Some(p.task.clone())).unwrap();
    (pc, machine, p.task)
}
