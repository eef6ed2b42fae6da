//! Command-line values of the core's named choices: the spellings and help lines are the
//! core's ([`Choice`]), so host-sim defines none of its own and cannot drift from the core,
//! the scene files or the firmware.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use spacearm_core::params::Choice;

/// The possible values of `T`: its names, each with its summary as help.
fn values<T: Choice>() -> impl Iterator<Item = PossibleValue> {
    T::ALL
        .iter()
        .map(|c| PossibleValue::new(c.name()).help(c.summary()))
}

/// A clap value parser for `T`, by the core's names (`--kernel fixed|f32`).
pub fn parser<T: Choice + Send + Sync>() -> impl TypedValueParser<Value = T> {
    PossibleValuesParser::new(values::<T>()).try_map(|name| named::<T>(&name))
}

/// One variant of a choice, or all of them (`plot --algorithm all`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selection<T> {
    /// This one.
    One(T),
    /// Every variant, in the core's order.
    All,
}

impl<T: Choice> Selection<T> {
    /// The selected variants.
    pub fn chosen(self) -> Vec<T> {
        match self {
            Selection::One(c) => vec![c],
            Selection::All => T::ALL.to_vec(),
        }
    }
}

impl<T: Choice> std::fmt::Display for Selection<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Selection::One(c) => f.write_str(c.name()),
            Selection::All => f.write_str(ALL),
        }
    }
}

/// The spelling of [`Selection::All`].
const ALL: &str = "all";

/// A clap value parser for a [`Selection`] of `T`: its names, or `all`.
pub fn selection<T: Choice + Send + Sync>() -> impl TypedValueParser<Value = Selection<T>> {
    let all = PossibleValue::new(ALL).help("All of them");
    PossibleValuesParser::new(values::<T>().chain([all])).try_map(|name| match name.as_str() {
        ALL => Ok(Selection::All),
        other => named::<T>(other).map(Selection::One),
    })
}

fn named<T: Choice>(name: &str) -> Result<T, String> {
    // The possible-values parser has checked the name already.
    T::from_name(name).ok_or_else(|| format!("unknown value '{name}'"))
}

/// The names of `T` as a scene-file message lists them: `"a" or "b"`, `"a", "b" or "c"`.
pub fn expected<T: Choice>() -> String {
    let names: Vec<String> = T::ALL.iter().map(|c| format!("{:?}", c.name())).collect();
    match names.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::builder::TypedValueParser;
    use spacearm_core::params::{Algorithm, MainAxis, Preset};

    #[test]
    fn a_selection_is_one_choice_or_all_of_them() {
        let parse = |s: &str| {
            let cmd = clap::Command::new("t");
            selection::<Algorithm>().parse_ref(&cmd, None, std::ffi::OsStr::new(s))
        };
        assert_eq!(
            parse("classic").ok(),
            Some(Selection::One(Algorithm::Classic))
        );
        assert_eq!(parse("all").ok(), Some(Selection::All));
        assert!(parse("Classic").is_err() && parse("").is_err());
        assert_eq!(Selection::<Algorithm>::All.chosen(), Algorithm::ALL);
        assert_eq!(Selection::One(Algorithm::Optimal).to_string(), "optimal");
    }

    #[test]
    fn scene_file_messages_list_the_names() {
        assert_eq!(expected::<MainAxis>(), r#""x" or "start-goal""#);
        assert_eq!(expected::<Preset>(), r#""paper", "tuned" or "robust""#);
        assert_eq!(
            expected::<Algorithm>(),
            r#""improved", "classic" or "optimal""#
        );
    }
}
