//! The shape every named choice shares: a name for command lines, files and JSON, a one-line
//! summary for help texts, and a `u8` code for the wire, all from one table per enum.
//!
//! [`choice!`] writes the enum and its table once, so that host tools and the firmware map
//! their spellings and bytes to the core's definition instead of repeating it.

/// A named choice: an enum whose every variant has a name, a summary and a wire code.
pub trait Choice: Copy + Eq + 'static {
    /// Every variant, in wire-code order.
    const ALL: &'static [Self];
    /// The name used on command lines, in scene files and in JSON.
    fn name(self) -> &'static str;
    /// One line for help texts.
    fn summary(self) -> &'static str;
    /// The variant called `name`, if any (exact, case-sensitive).
    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|c| c.name() == name)
    }
}

/// Defines a [`Choice`] enum from one row per variant: `Variant = (code, "name", "summary")`.
/// The summary is also the variant's first doc line; further `///` lines above a row follow it.
macro_rules! choice {
    (
        $(#[$meta:meta])*
        pub enum $ty:ident {
            $(
                $(#[$vmeta:meta])*
                $variant:ident = ($code:literal, $name:literal, $summary:literal),
            )+
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[repr(u8)]
        pub enum $ty {
            $(
                #[doc = $summary]
                #[doc = ""]
                $(#[$vmeta])*
                $variant = $code,
            )+
        }

        impl $ty {
            /// The name used on command lines, in scene files and in JSON.
            pub const fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name,)+
                }
            }

            /// The wire code (one byte; stable: new variants take new codes).
            pub const fn code(self) -> u8 {
                self as u8
            }

            /// The variant of a wire code, `None` for an unknown byte.
            pub const fn from_code(code: u8) -> Option<Self> {
                match code {
                    $($code => Some($ty::$variant),)+
                    _ => None,
                }
            }
        }

        impl $crate::params::Choice for $ty {
            const ALL: &'static [$ty] = &[$($ty::$variant,)+];

            fn name(self) -> &'static str {
                $ty::name(self)
            }

            fn summary(self) -> &'static str {
                match self {
                    $($ty::$variant => $summary,)+
                }
            }
        }

        impl core::fmt::Display for $ty {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

pub(crate) use choice;

#[cfg(test)]
mod tests {
    use super::Choice;
    use crate::params::{Algorithm, Heuristic, KernelKind, MainAxis, Objective, Preset};

    extern crate std;
    use std::vec::Vec;

    /// Names and codes are unique, round-trip, and the codes count up from 0 in `ALL` order.
    fn check<T: Choice + core::fmt::Debug>(
        codes: impl Fn(T) -> u8,
        back: impl Fn(u8) -> Option<T>,
    ) {
        let names: Vec<&str> = T::ALL.iter().map(|c| c.name()).collect();
        for (i, c) in T::ALL.iter().enumerate() {
            assert_eq!(T::from_name(c.name()), Some(*c));
            assert_eq!(usize::from(codes(*c)), i, "{c:?}");
            assert_eq!(back(codes(*c)), Some(*c));
            assert!(!c.summary().is_empty());
            assert_eq!(names.iter().filter(|n| **n == c.name()).count(), 1);
        }
        assert_eq!(back(T::ALL.len() as u8), None);
        assert_eq!(T::from_name(""), None);
    }

    #[test]
    fn every_choice_round_trips_its_names_and_codes() {
        check(Heuristic::code, Heuristic::from_code);
        check(Algorithm::code, Algorithm::from_code);
        check(Preset::code, Preset::from_code);
        check(Objective::code, Objective::from_code);
        check(KernelKind::code, KernelKind::from_code);
        check(MainAxis::code, MainAxis::from_code);
    }

    fn names<T: Choice>() -> Vec<&'static str> {
        T::ALL.iter().map(|c| c.name()).collect()
    }

    #[test]
    fn the_spellings_are_the_documented_ones() {
        // SPEC §1 and §7, and the command lines of host-sim.
        assert_eq!(names::<Heuristic>(), ["ratio", "product", "detour"]);
        assert_eq!(names::<Algorithm>(), ["improved", "classic", "optimal"]);
        assert_eq!(names::<Preset>(), ["paper", "tuned", "robust"]);
        assert_eq!(names::<Objective>(), ["length", "arm"]);
        assert_eq!(names::<KernelKind>(), ["fixed", "f32"]);
        assert_eq!(names::<MainAxis>(), ["x", "start-goal"]);
    }
}
