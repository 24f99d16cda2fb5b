//! File names derived from body names, safe on every common file system.

use std::collections::HashSet;

/// Characters no file name may hold on Windows (and `/` nowhere): replaced by `_`.
const FORBIDDEN: &[char] = &['<', '>', ':', '"', '/', '\\', '|', '?', '*'];

/// `name` as a file-name part: forbidden and control characters become `_`, as do trailing
/// dots and spaces (Windows drops them); an empty result becomes `_`.
pub fn safe_file_part(name: &str) -> String {
    let s: String = name.chars().map(|c| if FORBIDDEN.contains(&c) || c.is_control() { '_' } else { c }).collect();
    let kept = s.trim_end_matches(['.', ' ']);
    if kept.len() < s.len() || s.is_empty() {
        format!("{kept}_")
    } else {
        s
    }
}

/// Safe file-name parts that stay distinct: a name that becomes one already given (`a:b` and
/// `a_b`) gets `-2`, `-3`, … appended.
#[derive(Default)]
pub struct UniqueNames {
    given: HashSet<String>,
}

impl UniqueNames {
    /// The file-name part for `name`, distinct from every earlier one.
    pub fn file_part(&mut self, name: &str) -> String {
        let base = safe_file_part(name);
        let mut candidate = base.clone();
        let mut k = 2;
        while !self.given.insert(candidate.to_lowercase()) {
            candidate = format!("{base}-{k}");
            k += 1;
        }
        candidate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_safe_and_distinct() {
        assert_eq!(safe_file_part("boite:gauche_ext"), "boite_gauche_ext");
        assert_eq!(safe_file_part("a/b\\c?*"), "a_b_c__");
        assert_eq!(safe_file_part("arm."), "arm_");
        assert_eq!(safe_file_part(""), "_");
        let mut u = UniqueNames::default();
        assert_eq!(u.file_part("a:b"), "a_b");
        assert_eq!(u.file_part("a_b"), "a_b-2");
        assert_eq!(u.file_part("A_B"), "A_B-3");
    }
}
