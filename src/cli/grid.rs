//! The grid of `duet compare`: its size, checked before anything is built;
//! its cases, each made from its index alone (a shard builds only its own);
//! and its fingerprint, which every shard records so that `--merge` joins
//! only the shards of one grid. See docs/compare.md.

use duet::lang::set::Axis;
use duet::program::settings::ControllerChoice;

/// The most cases one command holds rows for (the whole grid unsharded or
/// merged, one slice with `--shard`): a row is a few hundred bytes, and a
/// case takes a fraction of a second to hours of runs at this size.
pub const MAX_CASES: u64 = 1_000_000;

/// The dimensions of a grid, in the order of its rows: controller, then
/// each `--set` axis (the last varying fastest), then the sample of the
/// uncertainty set, then the seed.
pub struct Grid<'a> {
    pub controllers: &'a [ControllerChoice],
    pub axes: &'a [Axis],
    /// `--samples N`: plants drawn from the script's uncertainty set.
    pub samples: Option<u64>,
    pub seeds: u64,
}

/// One case of the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Its place in the whole grid, from 0.
    pub index: u64,
    pub controller: ControllerChoice,
    /// The index of its value on each axis.
    pub values: Vec<usize>,
    /// The plant drawn from the uncertainty set, with `--samples`.
    pub sample: Option<u64>,
    pub seed: u64,
}

/// A grid with more cases than a number can hold, or than one command
/// holds rows for.
#[derive(Debug, Clone, PartialEq)]
pub struct TooLarge {
    /// Each dimension's size and what it counts.
    pub factors: Vec<(u64, String)>,
    /// The cases the command would hold, when they can be counted.
    pub cases: Option<u64>,
    /// `--shard K/N`'s N.
    pub slices: u64,
}

impl std::fmt::Display for TooLarge {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let product: Vec<String> = self
            .factors
            .iter()
            .map(|(n, what)| format!("{n} {what}"))
            .collect();
        let product = product.join(" × ");
        let approx: f64 = self.factors.iter().map(|(n, _)| *n as f64).product();
        match self.cases {
            None => write!(
                f,
                "the grid has {product} = about {approx:.3e} cases, more than duet can number"
            ),
            Some(n) if self.slices > 1 => write!(
                f,
                "the grid has {product} = {n} cases, and a slice of {} would hold {} rows; \
                 one command holds at most {MAX_CASES}",
                self.slices,
                n.div_ceil(self.slices)
            ),
            Some(n) => write!(
                f,
                "the grid has {product} = {n} cases; one command holds at most {MAX_CASES}"
            ),
        }
    }
}

impl Grid<'_> {
    /// The size of each dimension, in the order of the rows.
    fn dimensions(&self) -> Vec<(u64, String)> {
        let mut out = vec![(self.controllers.len() as u64, "controllers".to_string())];
        for a in self.axes {
            out.push((a.len() as u64, a.name.clone()));
        }
        if let Some(n) = self.samples {
            out.push((n, "samples".to_string()));
        }
        out.push((self.seeds, "seeds".to_string()));
        out
    }

    /// The number of cases, when a slice of `slices` of them is few enough
    /// for one command to hold.
    pub fn size(&self, slices: u64) -> Result<u64, TooLarge> {
        let factors = self.dimensions();
        let cases = factors.iter().try_fold(1u64, |n, (k, _)| n.checked_mul(*k));
        match cases {
            Some(n) if n.div_ceil(slices.max(1)) <= MAX_CASES => Ok(n),
            _ => Err(TooLarge {
                factors,
                cases,
                slices,
            }),
        }
    }

    /// Case `index` (below [`Grid::size`]): its place read as a number
    /// whose digits are the dimensions' indices, the seed the last digit.
    pub fn case(&self, index: u64) -> Case {
        let mut rest = index;
        let mut digit = |n: u64| {
            let d = rest % n.max(1);
            rest /= n.max(1);
            d
        };
        let seed = digit(self.seeds);
        let sample = self.samples.map(&mut digit);
        let mut values: Vec<usize> = self
            .axes
            .iter()
            .rev()
            .map(|a| digit(a.len() as u64) as usize)
            .collect();
        values.reverse();
        let controller = self.controllers[(rest as usize).min(self.controllers.len() - 1)];
        Case {
            index,
            controller,
            values,
            sample,
            seed,
        }
    }
}

/// What makes a grid: every shard of a sweep records it, and `--merge`
/// joins only shards whose fingerprints are equal.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Fingerprint {
    /// The script's name as given.
    pub script: String,
    /// [`hash`] of the script's bytes.
    pub script_hash: String,
    /// [`hash`] of the robot file's bytes, or `built-in`.
    pub robot_hash: String,
    /// The version of duet that ran the cases.
    pub duet: String,
    pub controllers: Vec<String>,
    /// Each `--set` axis: its name and its values as given.
    pub axes: Vec<(String, Vec<String>)>,
    /// `--samples N` and `--seed S`, with `--samples`.
    pub samples: Option<(u64, u64)>,
    pub seeds: u64,
    /// The slices the grid was cut into (`--shard K/N`'s N).
    pub slices: u64,
    /// Cases in the whole grid.
    pub cases: u64,
}

impl Fingerprint {
    /// What two fingerprints differ in, in words (empty when they are equal).
    pub fn differences(&self, other: &Fingerprint) -> Vec<String> {
        let mut out = Vec::new();
        let mut differ = |what: &str, a: String, b: String| {
            if a != b {
                out.push(format!("{what} ({a} against {b})"));
            }
        };
        differ(
            "the script",
            format!("{} {}", self.script, self.script_hash),
            format!("{} {}", other.script, other.script_hash),
        );
        differ(
            "the robot file",
            self.robot_hash.clone(),
            other.robot_hash.clone(),
        );
        differ("duet's version", self.duet.clone(), other.duet.clone());
        differ(
            "--controller",
            self.controllers.join(","),
            other.controllers.join(","),
        );
        let axes = |f: &Fingerprint| {
            let sets: Vec<String> = f
                .axes
                .iter()
                .map(|(n, v)| format!("{n}={}", v.join(",")))
                .collect();
            if sets.is_empty() {
                "none".to_string()
            } else {
                sets.join(" ")
            }
        };
        differ("--set", axes(self), axes(other));
        let samples = |f: &Fingerprint| match f.samples {
            Some((n, seed)) => format!("--samples {n} --seed {seed}"),
            None => "none".to_string(),
        };
        differ("the samples", samples(self), samples(other));
        differ("--seeds", self.seeds.to_string(), other.seeds.to_string());
        differ(
            "the number of slices",
            self.slices.to_string(),
            other.slices.to_string(),
        );
        differ("the cases", self.cases.to_string(), other.cases.to_string());
        out
    }
}

/// A fingerprint of `bytes`: 64-bit FNV-1a, written `fnv1a64:` and 16 hex
/// digits. It tells apart files given by mistake, not files forged to
/// collide, and it is the same on every machine and in every version.
pub fn hash(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a_matches_its_published_values() {
        // From the FNV reference test vectors.
        assert_eq!(hash(b""), "fnv1a64:cbf29ce484222325");
        assert_eq!(hash(b"a"), "fnv1a64:af63dc4c8601ec8c");
        assert_eq!(hash(b"foobar"), "fnv1a64:85944171f73967e8");
    }

    #[test]
    fn each_index_is_its_own_case_in_the_order_of_the_rows() {
        let controllers = [ControllerChoice::Vss, ControllerChoice::Pd];
        let grid = Grid {
            controllers: &controllers,
            axes: &[],
            samples: Some(3),
            seeds: 2,
        };
        assert_eq!(grid.size(1), Ok(12));
        let cases: Vec<(ControllerChoice, Option<u64>, u64)> = (0..12)
            .map(|i| grid.case(i))
            .map(|c| (c.controller, c.sample, c.seed))
            .collect();
        let mut expected = Vec::new();
        for c in controllers {
            for s in 0..3 {
                for seed in 0..2 {
                    expected.push((c, Some(s), seed));
                }
            }
        }
        assert_eq!(cases, expected);
    }

    #[test]
    fn a_grid_too_large_is_refused_with_its_size() {
        let controllers = [ControllerChoice::Vss];
        let grid = Grid {
            controllers: &controllers,
            axes: &[],
            samples: Some(u64::MAX / 2),
            seeds: 3,
        };
        let e = grid.size(1).unwrap_err();
        assert_eq!(e.cases, None);
        assert!(e.to_string().contains("1 controllers × "), "{e}");
        let grid = Grid {
            samples: Some(MAX_CASES),
            seeds: 2,
            ..grid
        };
        assert!(grid.size(1).is_err());
        assert_eq!(grid.size(2), Ok(2 * MAX_CASES));
    }
}
