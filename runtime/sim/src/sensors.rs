//! The PC05's sensors (paper §5.1): 12-bit joint encoders, load pins at the rod eyes,
//! chamber pressure transducers, sampled at the controller's sample time. Noise is drawn
//! from a seeded generator, so a run is reproducible bit for bit.

use excavator_control::{Machine, Sensors};

use crate::plant::Plant;
use crate::rng::Rng;

/// Sensor resolution and noise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorModel {
    /// Encoder resolution, bits (paper §5.1: 12), over each joint's range of motion.
    pub encoder_bits: u32,
    /// Whether the encoder's counts span the joint's range (a 12-bit converter on the
    /// angle sensor) rather than a full turn (a 4096-count rotary encoder).
    pub encoder_spans_joint_range: bool,
    /// Standard deviation of the load-pin noise, N.
    pub load_pin_noise: f64,
    /// Standard deviation of the pressure-transducer noise, Pa.
    pub pressure_noise: f64,
}

impl Default for SensorModel {
    /// 12 bits (PUB, paper §5.1) over the joint's range (EST: the paper does not say; a
    /// full turn makes the boom's quantisation 4× coarser, see docs/results.md); 50 N and
    /// 0.2 bar of noise (EST: a few tenths of a percent of full scale for a 60 kN load pin and
    /// a 250 bar transducer).
    fn default() -> Self {
        SensorModel { encoder_bits: 12, encoder_spans_joint_range: true, load_pin_noise: 50.0, pressure_noise: 2e4 }
    }
}

impl SensorModel {
    /// The encoder's angle quantum for a joint of range `span` (rad), rad.
    #[inline]
    pub fn encoder_step(&self, span: f64) -> f64 {
        let counts = f64::from(1u32 << self.encoder_bits.min(31));
        if self.encoder_spans_joint_range { span / counts } else { std::f64::consts::TAU / counts }
    }

    /// One sample of every sensor.
    pub fn read<M: Machine>(&self, plant: &Plant<M>, rng: &mut Rng) -> Sensors {
        self.read_with_forces(plant, &plant.rod_forces(), rng)
    }

    /// [`SensorModel::read`] with the plant's rod forces now, N, already evaluated.
    #[inline]
    pub fn read_with_forces<M: Machine>(&self, plant: &Plant<M>, forces: &[f64; 3], rng: &mut Rng) -> Sensors {
        let q = plant.state.q;
        let p = &plant.parameters;
        let mut s =
            Sensors { joint_angles: [0.0; 3], ram_forces: [0.0; 3], head_pressures: [0.0; 3], rod_pressures: [0.0; 3] };
        for i in 0..3 {
            let step = self.encoder_step(p.joint_upper[i] - p.joint_lower[i]);
            s.joint_angles[i] = nearest_whole(q[i] / step) * step;
            s.ram_forces[i] = forces[i] + self.load_pin_noise * rng.gaussian();
            s.head_pressures[i] = plant.state.p1[i] + self.pressure_noise * rng.gaussian();
            s.rod_pressures[i] = plant.state.p2[i] + self.pressure_noise * rng.gaussian();
        }
        s
    }
}

/// `x` rounded to the nearest whole number, ties to even. Baseline x86-64 has no rounding
/// instruction (SSE4.1), so `f64::round` is a call into libm, a tenth of the sensors'
/// cost; below 2⁵¹ in magnitude, adding and taking away 1.5·2⁵² leaves no fraction bits,
/// and above it every double is whole already.
#[inline]
fn nearest_whole(x: f64) -> f64 {
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    if x.abs() < 2_251_799_813_685_248.0 { (x + SHIFT) - SHIFT } else { x }
}

#[cfg(test)]
mod tests {
    use super::nearest_whole;

    #[test]
    fn nearest_whole_rounds_like_round_ties_even() {
        let mut cases =
            vec![0.0, -0.0, 0.5, 1.5, 2.5, -0.5, -1.5, 0.49999999999999994, 4095.5, -4095.49, 1e300, -1e300];
        cases.extend([2f64.powi(51) - 0.5, 2f64.powi(51), 2f64.powi(52) + 1.0, f64::INFINITY, f64::NEG_INFINITY]);
        cases.extend((0..20_000).map(|i| (i as f64 - 10_000.0) * 0.137));
        for x in cases {
            assert_eq!(nearest_whole(x), x.round_ties_even(), "{x}");
        }
        assert!(nearest_whole(f64::NAN).is_nan());
    }
}
