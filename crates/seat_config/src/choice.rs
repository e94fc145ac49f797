//! Named choices: every setting that is one of a fixed set of names (`suspension`, `mode`,
//! `pulse_shape`, `gravity`, `law`, ...) is an enum implementing [`Choice`], so its names are
//! written once, in the enum, and the "allowed ..." of every refusal is listed from it.

/// An enum whose values users name (ROS parameters, CLI flags, config files).
pub trait Choice: Copy + Sized + 'static {
    /// Every value, in the order the allowed names are listed.
    const ALL: &'static [Self];
    /// The name users type.
    fn name(self) -> &'static str;

    /// The value named `s`, or the error listing every allowed name.
    fn parse(s: &str) -> Result<Self, UnknownChoice> {
        Self::ALL.iter().copied().find(|c| c.name() == s).ok_or_else(|| UnknownChoice::new(s, Self::names()))
    }

    /// Every allowed name, in order.
    fn names() -> Vec<&'static str> {
        Self::ALL.iter().map(|c| c.name()).collect()
    }
}

/// A name that is none of a choice's values: `` `air`: allowed hydraulic, passive-mr, semi-active ``.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("`{given}`: allowed {}", allowed.join(", "))]
pub struct UnknownChoice {
    pub given: String,
    pub allowed: Vec<String>,
}

impl UnknownChoice {
    pub fn new(given: &str, allowed: impl IntoIterator<Item = impl Into<String>>) -> Self {
        UnknownChoice { given: given.into(), allowed: allowed.into_iter().map(Into::into).collect() }
    }
}

/// `impl FromStr` through [`Choice::parse`] (a blanket impl is not allowed for a foreign trait).
#[macro_export]
macro_rules! choice_from_str {
    ($t:ty) => {
        impl ::std::str::FromStr for $t {
            type Err = $crate::UnknownChoice;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                <$t as $crate::Choice>::parse(s)
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Gravity, PulseShape};

    #[test]
    fn an_unknown_name_lists_the_enums_own_names() {
        let e = "square".parse::<PulseShape>().unwrap_err();
        assert_eq!(e.to_string(), "`square`: allowed half_sine, triangle");
        assert_eq!("static".parse::<Gravity>(), Ok(Gravity::Static));
        for g in Gravity::ALL {
            assert_eq!(g.name().parse::<Gravity>(), Ok(*g));
        }
    }
}
