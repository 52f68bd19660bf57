//! Enums whose every variant has one name: its text in every output (CSV, JSON, tables) and,
//! where one is read, in input. [`named_enum!`] declares one with `Display` (the name),
//! `FromStr` (the name read back, anything else refused with the names known) and `Serialize`
//! (the name, as a string), so that a status or a kind is never a bare `&str` compared with `==`.

/// A name that is not one of an enum's.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("'{given}' is not a {what}; the names are {}", known.join(", "))]
pub struct UnknownName {
    /// What was to be named (the enum's name).
    pub what: &'static str,
    /// What was given.
    pub given: String,
    /// The names known.
    pub known: Vec<&'static str>,
}

/// Declares an enum whose variants each have a fixed name (see the module's documentation).
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $($(#[$vmeta:meta])* $variant:ident => $text:literal),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $name {
            $($(#[$vmeta])* $variant),+
        }

        impl $name {
            /// Every variant, in declaration order.
            $vis const ALL: &'static [$name] = &[$($name::$variant),+];

            /// The variant's name, as every output writes it.
            $vis fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $name {
            type Err = $crate::named::UnknownName;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                $name::ALL
                    .iter()
                    .copied()
                    .find(|v| v.name() == s)
                    .ok_or_else(|| $crate::named::UnknownName {
                        what: stringify!($name),
                        given: s.to_string(),
                        known: $name::ALL.iter().map(|v| v.name()).collect(),
                    })
            }
        }

        impl serde::Serialize for $name {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }
    };
}
pub(crate) use named_enum;

#[cfg(test)]
mod tests {
    named_enum! {
        /// A test enum.
        enum Colour {
            /// Red.
            Red => "red",
            /// Dark blue.
            DarkBlue => "dark blue",
        }
    }

    #[test]
    fn a_name_reads_back_as_its_variant_and_nothing_else_does() {
        for c in Colour::ALL {
            assert_eq!(c.name().parse::<Colour>(), Ok(*c));
            assert_eq!(c.to_string(), c.name());
            assert_eq!(
                serde_json::to_string(c).unwrap(),
                format!("\"{}\"", c.name())
            );
        }
        let e = "Red".parse::<Colour>().unwrap_err();
        assert_eq!(
            e.to_string(),
            "'Red' is not a Colour; the names are red, dark blue"
        );
    }
}
