//! A small command-line argument parser shared by the subcommands.

use super::CliError;

/// Parsed arguments: positionals in order, flags with values (repeatable), and switches.
#[derive(Debug, Default)]
pub struct Args {
    /// Arguments that are not flags, in order (negative numbers such as `-10` count as positionals).
    pub positional: Vec<String>,
    options: Vec<(String, String)>,
    switches: Vec<String>,
}

impl Args {
    /// Parses `args`; `with_value` lists flags that take a value (`--pose FILE`), `switches` those
    /// that do not (`--json`). Anything else starting with `--` is a usage error.
    pub fn parse(
        args: &[String],
        with_value: &[&str],
        switches: &[&str],
    ) -> Result<Args, CliError> {
        let mut parsed = Args::default();
        let mut it = args.iter();
        while let Some(arg) = it.next() {
            if !is_flag(arg) {
                parsed.positional.push(arg.clone());
                continue;
            }
            let (name, inline) = match arg.split_once('=') {
                Some((n, v)) if n.starts_with("--") => (n, Some(v.to_string())),
                _ => (arg.as_str(), None),
            };
            if with_value.contains(&name) || name == BVH_POSITIONS {
                let value = match inline {
                    Some(v) => v,
                    None => it
                        .next()
                        .cloned()
                        .ok_or_else(|| CliError::Usage(format!("{name} needs a value")))?,
                };
                parsed.options.push((name.to_string(), value));
            } else if switches.contains(&name) && inline.is_none() {
                parsed.switches.push(name.to_string());
            } else {
                return Err(CliError::Usage(format!("unknown option '{arg}'")));
            }
        }
        Ok(parsed)
    }

    /// The last value given for `flag`, if any.
    pub fn value(&self, flag: &str) -> Option<&str> {
        self.options
            .iter()
            .rev()
            .find(|(n, _)| n == flag)
            .map(|(_, v)| v.as_str())
    }

    /// Every value given for a repeatable `flag`, in order.
    pub fn values<'a>(&'a self, flag: &'a str) -> impl Iterator<Item = &'a str> + 'a {
        self.options
            .iter()
            .filter(move |(n, _)| n == flag)
            .map(|(_, v)| v.as_str())
    }

    /// Whether the switch `flag` was given.
    pub fn has(&self, flag: &str) -> bool {
        self.switches.iter().any(|s| s == flag)
    }

    /// The value of `flag` parsed as a finite number, if given.
    pub fn number(&self, flag: &str) -> Result<Option<f64>, CliError> {
        self.value(flag).map(|v| parse_number(flag, v)).transpose()
    }
}

/// The flag every subcommand that reads files takes: how BVH position channels are read.
pub const BVH_POSITIONS: &str = "--bvh-positions";

impl Args {
    /// How files are read: `--bvh-positions add|replace` (default: the rule).
    pub fn load_options(&self) -> Result<crate::io::LoadOptions, CliError> {
        let bvh_positions = self
            .value(BVH_POSITIONS)
            .map(|v| {
                crate::model::document::PositionChannels::parse(v).ok_or_else(|| {
                    CliError::Usage(format!("{BVH_POSITIONS}: '{v}' is not 'add' or 'replace'"))
                })
            })
            .transpose()?;
        Ok(crate::io::LoadOptions { bvh_positions })
    }
}

/// Parses a finite number, naming `what` in the error.
pub fn parse_number(what: &str, text: &str) -> Result<f64, CliError> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(CliError::Input(format!(
            "{what}: '{text}' is not a finite number"
        ))),
        Err(_) => Err(CliError::Input(format!("{what}: '{text}' is not a number"))),
    }
}

fn is_flag(arg: &str) -> bool {
    let mut chars = arg.chars();
    chars.next() == Some('-')
        && chars
            .next()
            .is_some_and(|c| !(c.is_ascii_digit() || c == '.'))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strings(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn negative_numbers_are_positional_and_flags_take_values() {
        let a = Args::parse(
            &strings(&["euler-ZYX", "-10", "20", "--to", "quat", "--json"]),
            &["--to"],
            &["--json"],
        )
        .unwrap();
        assert_eq!(a.positional, strings(&["euler-ZYX", "-10", "20"]));
        assert_eq!(a.value("--to"), Some("quat"));
        assert!(a.has("--json"));
    }

    #[test]
    fn repeated_values_and_unknown_flags() {
        let a = Args::parse(
            &strings(&["--target", "a=1,2,3", "--target=b=4,5,6"]),
            &["--target"],
            &[],
        )
        .unwrap();
        assert_eq!(
            a.values("--target").collect::<Vec<_>>(),
            vec!["a=1,2,3", "b=4,5,6"]
        );
        assert!(matches!(
            Args::parse(&strings(&["--bogus"]), &[], &[]),
            Err(CliError::Usage(_))
        ));
        assert!(matches!(
            Args::parse(&strings(&["--to"]), &["--to"], &[]),
            Err(CliError::Usage(_))
        ));
    }

    #[test]
    fn every_command_takes_bvh_positions() {
        let a = Args::parse(&strings(&["f.bvh", "--bvh-positions", "Replace"]), &[], &[]).unwrap();
        assert_eq!(
            a.load_options().unwrap().bvh_positions,
            Some(crate::model::document::PositionChannels::Replace)
        );
        let bad = Args::parse(&strings(&["--bvh-positions=both"]), &[], &[]).unwrap();
        assert!(matches!(bad.load_options(), Err(CliError::Usage(_))));
        let none = Args::parse(&strings(&["f.bvh"]), &[], &[]).unwrap();
        assert_eq!(none.load_options().unwrap().bvh_positions, None);
    }

    #[test]
    fn numbers_must_be_finite() {
        assert!(parse_number("x", "NaN").is_err());
        assert!(parse_number("x", "inf").is_err());
        assert_eq!(parse_number("x", " 2.5 ").unwrap(), 2.5);
    }
}
