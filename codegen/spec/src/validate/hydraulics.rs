//! The hydraulic circuit and servovalves (eqs. 24–26).

use super::context::{Context, join, num, written};
use crate::ir::{Hydraulics, Valve, ValveRating};
use crate::plausible;
use crate::raw::{RawHydraulics, RawValve};
use crate::units::Dimension;

pub fn hydraulics(cx: &mut Context, raw: &RawHydraulics, path: &str) -> Option<Hydraulics> {
    let supply =
        cx.positive_in(&join(path, "supply_pressure"), raw.supply_pressure.as_ref(), &plausible::SUPPLY_PRESSURE);
    let tank = cx.non_negative_in(&join(path, "tank_pressure"), raw.tank_pressure.as_ref(), &plausible::TANK_PRESSURE);
    let relief_path = join(path, "relief_pressure");
    let relief = cx.optional_in(&relief_path, raw.relief_pressure.as_ref(), &plausible::SUPPLY_PRESSURE);
    let bulk = cx.positive_in(&join(path, "bulk_modulus"), raw.bulk_modulus.as_ref(), &plausible::BULK_MODULUS);
    let leakage =
        cx.non_negative_in(&join(path, "internal_leakage"), raw.internal_leakage.as_ref(), &plausible::LEAKAGE);
    let (supply, tank) = (supply?, tank?);
    if tank >= supply {
        cx.error(
            &join(path, "tank_pressure"),
            format!(
                "the tank pressure must be below the supply pressure (got {}; supply {})",
                written_or(&raw.tank_pressure, tank),
                written_or(&raw.supply_pressure, supply)
            ),
        );
        return None;
    }
    let relief = relief.unwrap_or(supply);
    if relief < supply {
        cx.error(
            &relief_path,
            format!(
                "the relief pressure must be at least the supply pressure (got {}; supply {})",
                written_or(&raw.relief_pressure, relief),
                written_or(&raw.supply_pressure, supply)
            ),
        );
        return None;
    }
    Some(Hydraulics {
        supply_pressure: supply,
        tank_pressure: tank,
        relief_pressure: relief,
        bulk_modulus: bulk?,
        internal_leakage: leakage?,
    })
}

/// A servovalve: the flow gain K of eq. 25 directly, or the datasheet rating it follows
/// from, K = Q_N / (u_N √Δp_N) (flow Q_N at the rated voltage u_N and pressure drop Δp_N
/// per land).
pub fn valve(cx: &mut Context, raw: &RawValve, path: &str) -> Option<Valve> {
    let rated = [&raw.rated_flow, &raw.rated_pressure_drop, &raw.rated_voltage];
    let any_rated = rated.iter().any(|r| r.is_some());
    let (flow_gain, rating) = match (&raw.flow_gain, any_rated) {
        (Some(k), false) => (cx.positive_in(&join(path, "flow_gain"), Some(k), &plausible::FLOW_GAIN), None),
        (None, true) => {
            let flow = cx.positive_in(&join(path, "rated_flow"), raw.rated_flow.as_ref(), &plausible::RATED_FLOW);
            let dp_path = join(path, "rated_pressure_drop");
            let dp = cx.positive_in(&dp_path, raw.rated_pressure_drop.as_ref(), &plausible::RATED_PRESSURE_DROP);
            let u = cx.positive_in(&join(path, "rated_voltage"), raw.rated_voltage.as_ref(), &plausible::RATED_VOLTAGE);
            match (flow, dp, u) {
                (Some(flow), Some(pressure_drop), Some(voltage)) => {
                    (Some(flow / (voltage * pressure_drop.sqrt())), Some(ValveRating { flow, pressure_drop, voltage }))
                }
                _ => (None, None),
            }
        }
        (Some(_), true) => {
            cx.error(path, "give flow_gain or the rating (rated_flow, rated_pressure_drop, rated_voltage), not both");
            (None, None)
        }
        (None, false) => {
            cx.error(
                path,
                "missing flow_gain (m^3/(s V Pa^0.5)) or the rating rated_flow, rated_pressure_drop, rated_voltage",
            );
            (None, None)
        }
    };
    let range_path = join(path, "voltage_range");
    let range = cx.quantities(
        &range_path,
        raw.voltage_range.as_ref(),
        [Dimension::VOLTAGE; 2],
        "a range [min, max] of valve voltage",
    );
    let tau_path = join(path, "spool_time_constant");
    let tau = cx.optional_quantity(&tau_path, raw.spool_time_constant.as_ref(), Dimension::TIME);
    let tau = match tau {
        Some(t) if t <= 0.0 => {
            cx.error(&tau_path, format!("must be positive (got {} s; expected a time > 0)", num(t)));
            None
        }
        Some(t) => cx.plausible(&tau_path, raw.spool_time_constant.as_ref(), t, &plausible::SPOOL_TIME_CONSTANT),
        None => None,
    };
    let [lo, hi] = cx.plausible_items(&range_path, raw.voltage_range.as_ref(), range?, &plausible::VALVE_VOLTAGE)?;
    if !(lo < 0.0 && hi > 0.0) {
        cx.error(
            &range_path,
            format!("the valve voltage range must contain 0 strictly inside (got [{} V, {} V])", num(lo), num(hi)),
        );
        return None;
    }
    if let Some(r) = &rating
        && r.voltage > lo.abs().max(hi)
    {
        let [u, lo, hi] = crate::fmt::faithful([r.voltage, lo, hi], |[u, lo, hi]| u > lo.abs().max(hi));
        cx.error(
            &join(path, "rated_voltage"),
            format!("the rated voltage {u} V lies outside the voltage range [{lo} V, {hi} V]"),
        );
    }
    Some(Valve { flow_gain: flow_gain?, voltage_min: lo, voltage_max: hi, spool_time_constant: tau, rating })
}

/// A value as the user wrote it, or in SI when nothing was written.
fn written_or(leaf: &Option<serde_yaml::Value>, si: f64) -> String {
    leaf.as_ref().map_or_else(|| format!("{} Pa", num(si)), written)
}
