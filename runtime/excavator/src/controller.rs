//! The controller types of a generated machine: the control crate's cascade with the gains
//! compiled into the machine's crate (`machine!` writes `Controller`, `PositionController` and
//! `HybridController` as [`GeneratedController`]s of its machine).

use core::marker::PhantomData;

use excavator_control::hybrid::HybridLaw;
use excavator_control::impedance::ImpedanceLaw;
use excavator_control::position::PositionLaw;
use excavator_control::{Cascade, ControllerGains, Machine, Matrix3, OuterLaw, Output, Sensors, TipReference};

/// The gains a machine's crate was compiled with: its spec's `controller:` section and the
/// inverses the impedance law needs, computed when the spec was compiled.
pub trait CompiledGains: Machine + Copy + Default {
    /// The spec's `controller:` section in SI.
    const GAINS: ControllerGains;
    /// M_t⁻¹ of the target impedance (eq. 12).
    const M_T_INVERSE: Matrix3<f64>;
    /// (M_t + B_t·T + K_t·T²)⁻¹, the implicit step of the target impedance at the outer law's
    /// sample time T.
    const IMPLICIT_STEP_INVERSE: Matrix3<f64>;
}

/// An outer law built from a machine's compiled gains.
pub trait FromCompiledGains<M: CompiledGains> {
    fn from_compiled_gains() -> Self;
}

impl<M: CompiledGains> FromCompiledGains<M> for ImpedanceLaw {
    fn from_compiled_gains() -> Self {
        ImpedanceLaw::with_inverses(M::GAINS.impedance, M::GAINS.sample_time, M::M_T_INVERSE, M::IMPLICIT_STEP_INVERSE)
    }
}

impl<M: CompiledGains> FromCompiledGains<M> for PositionLaw {
    fn from_compiled_gains() -> Self {
        PositionLaw::new(M::GAINS.position)
    }
}

impl<M: CompiledGains> FromCompiledGains<M> for HybridLaw {
    fn from_compiled_gains() -> Self {
        HybridLaw::new(M::GAINS.hybrid, M::GAINS.position, M::GAINS.sample_time)
    }
}

/// A cascade of outer law `L` driving machine `M` with the gains compiled into `M`'s crate.
///
/// Call [`Self::step`] every axis sample (`GAINS.axis_sample_time`); the outer law runs inside
/// it every `GAINS.sample_time`.
#[derive(Clone, Debug)]
pub struct GeneratedController<M, L> {
    cascade: Cascade<L>,
    machine: PhantomData<M>,
}

impl<M: CompiledGains, L: OuterLaw + FromCompiledGains<M>> GeneratedController<M, L> {
    pub fn new() -> Self {
        Self { cascade: Cascade::with_law(&M::default(), &M::GAINS, L::from_compiled_gains()), machine: PhantomData }
    }

    /// One axis sample: sensor readings and the tip reference in, three valve voltages and
    /// the diagnostics out.
    pub fn step(&mut self, reference: &TipReference, sensors: &Sensors) -> Output {
        self.cascade.step(&M::default(), reference, sensors)
    }

    /// Forgets all state (integrals, observers, set-points).
    pub fn reset(&mut self) {
        self.cascade.reset();
    }

    /// The cascade, for its state (sliding variables, observer estimates).
    pub fn cascade(&self) -> &Cascade<L> {
        &self.cascade
    }
}

impl<M: CompiledGains, L: OuterLaw + FromCompiledGains<M>> Default for GeneratedController<M, L> {
    fn default() -> Self {
        Self::new()
    }
}
