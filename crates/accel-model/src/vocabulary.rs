//! The one vocabulary: every enumerated input and output of the model, each declared once
//! with `words!` beside the type it names, with its canonical wire spelling and the other
//! spellings it is known by (docs/api.md lists them). Every form reads a word through
//! [`Words::from_word`]: a JSON body and a query string through the `serde` feature's
//! `Deserialize`, a fleet table's cell directly; answers and the OpenAPI document (the
//! `utoipa` feature) use the canonical spelling only. Also here: the fleet table's other cell
//! readers (the turbo flag, gear ratios).

use std::borrow::Cow;

/// An enumerated input or output, with its words (declared by the crate's `words!` macro).
pub trait Words: Copy + 'static {
    /// The type's name in the OpenAPI document.
    const NAME: &'static str;
    /// Its description (the type's doc comment, one line a line).
    const DOC: &'static [&'static str];
    /// Every accepted spelling with its value: the canonical ones first, in declaration order.
    const WORDS: &'static [(&'static str, Self)];
    /// The canonical spellings, one a value, in declaration order.
    const CANONICAL: &'static [&'static str];

    /// The canonical spelling.
    fn word(self) -> &'static str;

    /// The value a spelling names: exactly as declared, or with its case folded.
    ///
    /// ```
    /// use accel_model::specs::Body;
    /// use accel_model::vocabulary::Words;
    /// assert_eq!(Body::from_word("suv/crossover"), Some(Body::SuvCrossover));
    /// assert_eq!(Body::from_word("Estate"), Some(Body::Stationwagon));
    /// assert_eq!(Body::SuvCrossover.word(), "suv_crossover");
    /// assert_eq!(Body::from_word("boat"), None);
    /// ```
    fn from_word(word: &str) -> Option<Self> {
        let exact = Self::WORDS.iter().find(|(w, _)| *w == word);
        exact
            .or_else(|| {
                let folded = word.to_lowercase();
                Self::WORDS.iter().find(|(w, _)| *w == folded)
            })
            .map(|&(_, v)| v)
    }

    /// The other spellings of `self`.
    fn aliases(self) -> impl Iterator<Item = &'static str>
    where
        Self: PartialEq,
    {
        let canonical = self.word();
        Self::WORDS
            .iter()
            .filter(move |(w, v)| *v == self && *w != canonical)
            .map(|(w, _)| *w)
    }

    /// The rule for people, with the word refused: `must be a, b or c (also x, y) (got "w")`.
    fn rule(word: &str) -> String {
        let canonical = Self::CANONICAL;
        let listed = match canonical.split_last() {
            Some((last, [])) => (*last).to_owned(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
            None => String::new(),
        };
        let others: Vec<&str> = Self::WORDS[canonical.len()..]
            .iter()
            .map(|(w, _)| *w)
            .collect();
        let also = if others.is_empty() {
            String::new()
        } else {
            format!(" (also {})", others.join(", "))
        };
        format!("must be {listed}{also} (got {word:?})")
    }

    /// The description of the document: the doc comment, and the other spellings accepted.
    fn description() -> Cow<'static, str> {
        let doc: Vec<&str> = Self::DOC
            .iter()
            .map(|l| l.strip_prefix(' ').unwrap_or(l))
            .collect();
        let mut text = doc.join("\n");
        let others: Vec<String> = Self::WORDS[Self::CANONICAL.len()..]
            .iter()
            .map(|&(w, v)| format!("`{w}` ({})", v.word()))
            .collect();
        if !others.is_empty() {
            text.push_str(&format!(
                " Also accepted, in any case: {}.",
                others.join(", ")
            ));
        }
        Cow::Owned(text)
    }
}

/// Declares an enum of the vocabulary: its variants, each with its canonical spelling and
/// `|` its other spellings, and the name of its schema in the OpenAPI document. Derives
/// `Debug, Clone, Copy, PartialEq, Eq, Hash` and [`Words`]; with the `serde` feature
/// `Serialize` (the canonical word) and `Deserialize` (any word, [`Words::from_word`]); with
/// the `utoipa` feature `ToSchema` (a string of the canonical words).
macro_rules! words {
    (
        $(#[doc = $doc:literal])*
        #[schema = $schema:literal]
        $vis:vis enum $name:ident {
            $(
                $(#[doc = $vdoc:literal])*
                $variant:ident = $word:literal $(| $alias:literal)*,
            )+
        }
    ) => {
        $(#[doc = $doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        $vis enum $name {
            $( $(#[doc = $vdoc])* $variant, )+
        }

        impl $crate::vocabulary::Words for $name {
            const NAME: &'static str = $schema;
            const DOC: &'static [&'static str] = &[$($doc),*];
            const WORDS: &'static [(&'static str, Self)] =
                &[$( ($word, Self::$variant), )+ $($( ($alias, Self::$variant), )*)+];
            const CANONICAL: &'static [&'static str] = &[$($word),+];
            fn word(self) -> &'static str {
                match self { $( Self::$variant => $word, )+ }
            }
        }

        impl ::std::fmt::Display for $name {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str($crate::vocabulary::Words::word(*self))
            }
        }

        #[cfg(feature = "serde")]
        impl ::serde::Serialize for $name {
            fn serialize<S: ::serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str($crate::vocabulary::Words::word(*self))
            }
        }

        #[cfg(feature = "serde")]
        impl<'de> ::serde::Deserialize<'de> for $name {
            fn deserialize<D: ::serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                $crate::vocabulary::deserialize(d)
            }
        }

        #[cfg(feature = "utoipa")]
        impl ::utoipa::PartialSchema for $name {
            fn schema() -> ::utoipa::openapi::RefOr<::utoipa::openapi::schema::Schema> {
                $crate::vocabulary::schema::<Self>()
            }
        }

        #[cfg(feature = "utoipa")]
        impl ::utoipa::ToSchema for $name {
            fn name() -> ::std::borrow::Cow<'static, str> {
                ::std::borrow::Cow::Borrowed($schema)
            }
        }
    };
}
pub(crate) use words;

/// A word of `T` as a fleet table's cell gives it.
///
/// # Errors
/// [`Words::rule`], with the word, for any other word.
pub fn read<T: Words>(word: &str) -> Result<T, String> {
    T::from_word(word).ok_or_else(|| T::rule(word))
}

/// Reads any spelling of `T` from a string; anything else is refused with the canonical words.
///
/// # Errors
/// For a string that is no word of `T`, the vocabulary's own rule ([`Words::rule`]: the words
/// it takes and the one given), as a fleet table's cell is refused; `invalid type` for the rest.
#[cfg(feature = "serde")]
pub fn deserialize<'de, D: serde::Deserializer<'de>, T: Words>(d: D) -> Result<T, D::Error> {
    struct Visit<T>(std::marker::PhantomData<T>);
    impl<T: Words> serde::de::Visitor<'_> for Visit<T> {
        type Value = T;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "one of `{}`", T::CANONICAL.join("`, `"))
        }
        fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<T, E> {
            T::from_word(v).ok_or_else(|| E::custom(T::rule(v)))
        }
    }
    d.deserialize_str(Visit(std::marker::PhantomData))
}

/// `T`'s schema: a string of its canonical words, described by its doc and its other words.
#[cfg(feature = "utoipa")]
pub fn schema<T: Words>() -> utoipa::openapi::RefOr<utoipa::openapi::schema::Schema> {
    use utoipa::openapi::schema::{ObjectBuilder, SchemaType, Type};
    ObjectBuilder::new()
        .schema_type(SchemaType::Type(Type::String))
        .enum_values(Some(T::CANONICAL.iter().copied()))
        .description(Some(T::description()))
        .into()
}

/// Most gears a gearbox of the table may have.
pub const MAX_GEARS: usize = 12;

/// `yes`/`true`/`1` (turbocharged or supercharged) or `no`/`false`/`0` (also when not given).
///
/// ```
/// use accel_model::vocabulary::turbo;
/// assert_eq!(turbo(Some("yes")), Ok(true));
/// assert_eq!(turbo(None), Ok(false));
/// assert!(turbo(Some("twin")).is_err());
/// ```
///
/// # Errors
/// The rule, with the word, for any other word.
pub fn turbo(word: Option<&str>) -> Result<bool, String> {
    match word {
        Some("yes" | "true" | "1") => Ok(true),
        None | Some("no" | "false" | "0") => Ok(false),
        Some(w) => Err(format!("must be yes or no (got {w:?})")),
    }
}

/// `[4.1- 2.16- 1.34]` (the development table's form), `4.1 2.16 1.34` or `4.1;2.16;1.34`:
/// 1 to [`MAX_GEARS`] positive ratios, first gear first.
///
/// ```
/// use accel_model::vocabulary::gear_ratios;
/// assert_eq!(gear_ratios("[3.55- 1.9- 1.31]"), Ok(vec![3.55, 1.9, 1.31]));
/// assert!(gear_ratios("[3.55- 0]").is_err());
/// ```
///
/// # Errors
/// The rule, with the cell, for anything else.
pub fn gear_ratios(cell: &str) -> Result<Vec<f64>, String> {
    let inner = cell.trim().trim_start_matches('[').trim_end_matches(']');
    let parsed: Option<Vec<f64>> = inner
        .split(|c: char| c == '-' || c == ';' || c == '|' || c.is_whitespace())
        .filter(|p| !p.is_empty())
        .map(str::parse::<f64>)
        .collect::<Result<_, _>>()
        .ok();
    parsed
        .filter(|v| (1..=MAX_GEARS).contains(&v.len()))
        .filter(|v| v.iter().all(|&g| g.is_finite() && g > 0.0))
        .ok_or_else(|| {
            format!("must be 1 to 12 positive ratios, first gear first, as [4.1- 2.16- …] or space-separated (got {cell:?})")
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::extended::DrivenAxle;
    use crate::specs::{Body, Fuel, Transmission};

    #[test]
    fn every_spelling_of_every_form_is_read_and_others_are_refused_with_the_words() {
        // The fleet table's words and the JSON body's, one vocabulary.
        assert_eq!(DrivenAxle::from_word("4wd"), Some(DrivenAxle::All));
        assert_eq!(DrivenAxle::from_word("front+rear"), Some(DrivenAxle::All));
        assert_eq!(DrivenAxle::from_word("all"), Some(DrivenAxle::All));
        assert_eq!(Body::from_word("estate"), Some(Body::Stationwagon));
        assert_eq!(Body::from_word("suv_crossover"), Some(Body::SuvCrossover));
        assert_eq!(Body::from_word("SUV/Crossover"), Some(Body::SuvCrossover));
        assert_eq!(Body::from_word("Coupé"), Some(Body::Coupe));
        assert_eq!(
            Transmission::from_word("auto"),
            Some(Transmission::Automatic)
        );
        assert_eq!(Fuel::from_word("gasoline"), Some(Fuel::Petrol));
        assert_eq!(DrivenAxle::from_word("both"), None);
        assert_eq!(
            DrivenAxle::rule("both"),
            "must be front, rear or all (also fwd, rwd, front+rear, awd, 4wd) (got \"both\")"
        );
        assert_eq!(
            DrivenAxle::All.aliases().collect::<Vec<_>>(),
            ["front+rear", "awd", "4wd"]
        );
        // Every spelling of every value reads back to it, and the canonical one comes first.
        fn round_trip<T: Words + PartialEq + std::fmt::Debug>() {
            for &(w, v) in T::WORDS {
                assert_eq!(T::from_word(w), Some(v), "{w}");
                assert_eq!(T::from_word(&w.to_uppercase()), Some(v), "{w}");
            }
            for (k, &w) in T::CANONICAL.iter().enumerate() {
                assert_eq!(T::WORDS[k].0, w);
                assert_eq!(T::WORDS[k].1.word(), w);
            }
            let mut words: Vec<&str> = T::WORDS.iter().map(|(w, _)| *w).collect();
            words.sort_unstable();
            words.dedup();
            assert_eq!(
                words.len(),
                T::WORDS.len(),
                "a word names two values of {}",
                T::NAME
            );
        }
        round_trip::<Body>();
        round_trip::<DrivenAxle>();
        round_trip::<Fuel>();
        round_trip::<Transmission>();
        round_trip::<crate::specs::Physics>();
        round_trip::<crate::dynamics::road::Surface>();
        round_trip::<crate::dynamics::forces::Limit>();
        round_trip::<crate::dynamics::run::StopReason>();
        round_trip::<crate::calibration::Parameter>();
        round_trip::<crate::following::Rule>();
    }

    #[test]
    fn the_table_cells_that_are_no_enumeration_are_read_as_before() {
        assert_eq!(turbo(Some("1")), Ok(true));
        assert_eq!(
            gear_ratios("4.1;2.16 1.34|1"),
            Ok(vec![4.1, 2.16, 1.34, 1.0])
        );
        assert!(gear_ratios(&"1 ".repeat(13)).is_err());
        assert!(gear_ratios("[]").is_err());
    }
}
