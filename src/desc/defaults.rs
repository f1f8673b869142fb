//! Defaults for fields that graph files may leave out.

use super::Compare;

pub(super) fn one() -> u32 {
    1
}

pub(super) fn vs_main() -> String {
    "vs_main".into()
}

pub(super) fn fs_main() -> Option<String> {
    Some("fs_main".into())
}

pub(super) fn cs_main() -> String {
    "cs_main".into()
}

pub(super) fn yes() -> bool {
    true
}

pub(super) fn less() -> Compare {
    Compare::Less
}
