//! Comfort, ISO 2631-1:1997 clause 8 and Annex C.
//!
//! * 8.2.2, eq. (10): the point vibration total value
//!   `a_v = (k_x^2 a_wx^2 + k_y^2 a_wy^2 + k_z^2 a_wz^2)^(1/2)` with the
//!   weightings and comfort multiplying factors of clause 8.2.2.2 / Table 1
//!   per measuring point ([`Point`]): seated, seat surface x, y, z: Wd, Wd,
//!   Wk, k = 1, 1, 1; seat back x, y, z: Wc, Wd, Wd, k = 0.8, 0.5, 0.4;
//!   feet x, y, z: Wk, k = 0.25, 0.25, 0.4; standing, floor x, y, z: Wd, Wd,
//!   Wk, k = 1.
//! * 8.2.3: with several points, the overall vibration total value is the
//!   root-sum-square of the point values.
//! * 8.2.5 / Annex C.2.3: likely reactions ([`REACTIONS`]). The standard
//!   prints overlapping ranges (people differ). wbv reports *every* range
//!   that contains the value, in order, and joins them with " / " for the
//!   one-line label: a_v = 0.55 m/s^2 is "a little uncomfortable / fairly
//!   uncomfortable". Ranges are closed at both printed ends except the two
//!   open ones ("less than 0.315", "greater than 2"): 0.315 is "a little
//!   uncomfortable" only, 2.0 is "very uncomfortable" only, 2.0001 is "very
//!   uncomfortable / extremely uncomfortable".

use crate::weighting::Weighting;
use serde::{Deserialize, Serialize};

/// A measuring point of clause 8.2.2.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash, PartialOrd, Ord)]
#[serde(rename_all = "kebab-case")]
pub enum Point {
    /// Seated, seat surface (translational).
    SeatSurface,
    /// Seated, seat back.
    SeatBack,
    /// Seated, feet.
    Feet,
    /// Standing, floor.
    Floor,
}

impl Point {
    /// All points, in the order of clause 8.2.2.2.
    pub const ALL: [Point; 4] = [
        Point::SeatSurface,
        Point::SeatBack,
        Point::Feet,
        Point::Floor,
    ];

    /// Weightings x, y, z (ISO 2631-1 Table 1 and 8.2.2.2).
    pub fn weightings(self) -> [Weighting; 3] {
        use Weighting::*;
        match self {
            Point::SeatSurface | Point::Floor => [Wd, Wd, Wk],
            Point::SeatBack => [Wc, Wd, Wd],
            Point::Feet => [Wk, Wk, Wk],
        }
    }

    /// Comfort multiplying factors k x, y, z (8.2.2.2).
    pub fn k(self) -> [f64; 3] {
        match self {
            Point::SeatSurface | Point::Floor => [1.0, 1.0, 1.0],
            Point::SeatBack => [0.8, 0.5, 0.4],
            Point::Feet => [0.25, 0.25, 0.4],
        }
    }

    /// Name as used on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Point::SeatSurface => "seat-surface",
            Point::SeatBack => "seat-back",
            Point::Feet => "feet",
            Point::Floor => "floor",
        }
    }
}

impl std::str::FromStr for Point {
    type Err = crate::Error;
    fn from_str(s: &str) -> crate::Result<Point> {
        let t = s.trim().to_ascii_lowercase();
        let alias = match t.as_str() {
            "seat" => "seat-surface",
            "back" => "seat-back",
            "foot" => "feet",
            other => other,
        };
        Point::ALL
            .into_iter()
            .find(|p| p.name() == alias)
            .ok_or_else(|| crate::Error::Unknown {
                what: "comfort point".into(),
                name: s.into(),
                valid: Point::ALL.iter().map(|p| p.name().to_string()).collect(),
            })
    }
}

/// One likely reaction of Annex C.2.3: a range `[lo, hi]` of a_v, m/s^2
/// (`lo = 0` open below 0.315; `hi = inf` open above 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reaction {
    pub label: &'static str,
    pub lo: f64,
    pub hi: f64,
}

/// ISO 2631-1 Annex C.2.3, as printed (overlapping).
pub const REACTIONS: [Reaction; 6] = [
    Reaction {
        label: "not uncomfortable",
        lo: 0.0,
        hi: 0.315,
    },
    Reaction {
        label: "a little uncomfortable",
        lo: 0.315,
        hi: 0.63,
    },
    Reaction {
        label: "fairly uncomfortable",
        lo: 0.5,
        hi: 1.0,
    },
    Reaction {
        label: "uncomfortable",
        lo: 0.8,
        hi: 1.6,
    },
    Reaction {
        label: "very uncomfortable",
        lo: 1.25,
        hi: 2.5,
    },
    Reaction {
        label: "extremely uncomfortable",
        lo: 2.0,
        hi: f64::INFINITY,
    },
];

/// Every reaction whose range contains `av` (see the module docs for the
/// ends). Empty for a negative or non-finite value.
pub fn reactions(av: f64) -> Vec<&'static str> {
    if !(av.is_finite() && av >= 0.0) {
        return Vec::new();
    }
    REACTIONS
        .iter()
        .enumerate()
        .filter(|(i, r)| match i {
            0 => av < r.hi,
            5 => av > r.lo,
            _ => av >= r.lo && av <= r.hi,
        })
        .map(|(_, r)| r.label)
        .collect()
}

/// Point vibration total value, eq. (10), from the point's weighted r.m.s.
/// per axis (an absent axis counts 0).
pub fn point_value(point: Point, aw: [Option<f64>; 3]) -> f64 {
    let k = point.k();
    (0..3)
        .map(|i| (k[i] * aw[i].unwrap_or(0.0)).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// One point of a comfort evaluation.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct PointComfort {
    pub point: Point,
    /// Weightings used x, y, z.
    pub weightings: [Weighting; 3],
    /// Comfort multiplying factors x, y, z.
    pub k: [f64; 3],
    /// Weighted r.m.s. per axis (null if the axis was not measured), m/s^2.
    pub aw: [Option<f64>; 3],
    /// Point vibration total value a_v, m/s^2.
    pub av: f64,
}

/// A comfort evaluation (`comfort` in `wbv analyze --comfort`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Comfort {
    pub points: Vec<PointComfort>,
    /// Overall vibration total value (8.2.3), m/s^2; equals the point
    /// value for one point.
    pub overall: f64,
    /// Every Annex C reaction whose range contains `overall`.
    pub reactions: Vec<String>,
    /// The reactions joined by " / ".
    pub reaction: String,
}

impl Comfort {
    /// Evaluate points given as (point, weighted r.m.s. per axis measured
    /// with that point's weightings).
    pub fn from_points(points: &[(Point, [Option<f64>; 3])]) -> Comfort {
        let points: Vec<PointComfort> = points
            .iter()
            .map(|&(point, aw)| PointComfort {
                point,
                weightings: point.weightings(),
                k: point.k(),
                aw,
                av: point_value(point, aw),
            })
            .collect();
        let overall = points.iter().map(|p| p.av * p.av).sum::<f64>().sqrt();
        let reactions: Vec<String> = reactions(overall).into_iter().map(String::from).collect();
        Comfort {
            reaction: reactions.join(" / "),
            reactions,
            points,
            overall,
        }
    }
}
