//! The nine loads of the heat balance and their total (docs/model.md, "The heat balance:
//! nine loads"): one table of keys, CSV columns, display names and units, which every
//! consumer that names a load reads.

use std::ops::{Index, IndexMut};

/// One load on the cabin (air and interior mass), W; positive heats the cabin.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Load {
    /// Occupants' metabolic heat, sensible and latent.
    Met,
    /// Direct, diffuse and ground-reflected sun reaching the cabin (through glass and walls).
    Dir,
    Dif,
    Ref,
    /// What the walls push in besides their solar parts (outside air, stored heat).
    Amb,
    /// Exhaust tunnel and engine bay through floor and firewall (ICE).
    Exh,
    Eng,
    /// Outside air leaking in through body gaps.
    Ven,
    /// Supply air of the HVAC loop.
    Hvac,
    /// The sum of the nine.
    Tot,
}

/// How a load is named and shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoadInfo {
    /// Short key, the stem of every other name: `q_met`.
    pub key: &'static str,
    /// The signal's name in the trace (CSV column, Rerun path): `q_met_w`.
    pub column: &'static str,
    /// Display name.
    pub name: &'static str,
    /// Display name of at most 11 characters (narrow panels).
    pub label: &'static str,
    /// Unit of the signal.
    pub unit: &'static str,
}

const fn info(
    key: &'static str,
    column: &'static str,
    name: &'static str,
    label: &'static str,
) -> LoadInfo {
    LoadInfo {
        key,
        column,
        name,
        label,
        unit: "W",
    }
}

/// In the order of [`Load::ALL`].
const TABLE: [LoadInfo; 10] = [
    info("q_met", "q_met_w", "metabolic", "metabolic"),
    info("q_dir", "q_dir_w", "sun direct", "sun direct"),
    info("q_dif", "q_dif_w", "sun diffuse", "sun diffuse"),
    info("q_ref", "q_ref_w", "sun reflected", "sun reflect"),
    info("q_amb", "q_amb_w", "ambient", "ambient"),
    info("q_exh", "q_exh_w", "exhaust", "exhaust"),
    info("q_eng", "q_eng_w", "engine", "engine"),
    info("q_ven", "q_ven_w", "ventilation", "ventilation"),
    info("q_hvac", "q_hvac_w", "hvac", "hvac"),
    info("q_tot", "q_tot_w", "total", "total"),
];

impl Load {
    /// The nine loads, then their total.
    pub const ALL: [Load; 10] = [
        Load::Met,
        Load::Dir,
        Load::Dif,
        Load::Ref,
        Load::Amb,
        Load::Exh,
        Load::Eng,
        Load::Ven,
        Load::Hvac,
        Load::Tot,
    ];

    /// The nine loads without their total.
    pub const NINE: [Load; 9] = [
        Load::Met,
        Load::Dir,
        Load::Dif,
        Load::Ref,
        Load::Amb,
        Load::Exh,
        Load::Eng,
        Load::Ven,
        Load::Hvac,
    ];

    pub const fn info(self) -> &'static LoadInfo {
        &TABLE[self as usize]
    }
}

/// A value for each load and the total (W for rates; J when integrated over a run).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads([f64; 10]);

impl Index<Load> for Loads {
    type Output = f64;
    #[inline(always)]
    fn index(&self, l: Load) -> &f64 {
        &self.0[l as usize]
    }
}

impl IndexMut<Load> for Loads {
    #[inline(always)]
    fn index_mut(&mut self, l: Load) -> &mut f64 {
        &mut self.0[l as usize]
    }
}

impl Loads {
    /// The nine loads, the total from their sum (in the order of [`Load::ALL`]).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn new(
        met: f64,
        dir: f64,
        dif: f64,
        refl: f64,
        amb: f64,
        exh: f64,
        eng: f64,
        ven: f64,
        hvac: f64,
    ) -> Loads {
        let tot = met + dir + dif + refl + amb + exh + eng + ven + hvac;
        Loads([met, dir, dif, refl, amb, exh, eng, ven, hvac, tot])
    }

    /// Each value through `f` (a change of unit).
    pub fn map(self, f: impl Fn(f64) -> f64) -> Loads {
        Loads(self.0.map(f))
    }

    /// Each load with its value, total last.
    pub fn iter(&self) -> impl Iterator<Item = (Load, f64)> + '_ {
        Load::ALL.into_iter().zip(self.0)
    }

    /// `self += a x + b y`, load by load (how a step applies two evaluations).
    #[inline(always)]
    pub fn as_slice(&self) -> &[f64] {
        &self.0
    }

    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.0
    }

    pub fn add_weighted(&mut self, a: f64, x: &Loads, b: f64, y: &Loads) {
        for ((s, x), y) in self.0.iter_mut().zip(&x.0).zip(&y.0) {
            *s += a * x + b * y;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_in_the_enum_s_order_and_names_agree() {
        for (i, l) in Load::ALL.iter().enumerate() {
            assert_eq!(*l as usize, i);
            let f = l.info();
            assert_eq!(f.column, format!("{}_{}", f.key, f.unit.to_lowercase()));
            assert!(f.label.chars().count() <= 11, "{}", f.label);
        }
        assert_eq!(&Load::ALL[..9], &Load::NINE[..]);
    }

    #[test]
    fn total_is_the_sum_of_the_nine() {
        let l = Loads::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, -9.0);
        assert_eq!(l[Load::Tot], 27.0);
        assert_eq!(l[Load::Ref], 4.0);
        assert_eq!(l.iter().count(), 10);
    }
}
