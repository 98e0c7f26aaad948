//! Names that become file names inside an output directory (case ids, the spec's
//! `timeseries` entries, DLC ids): one plain component each, so that no name from a spec can
//! write outside the directory.

/// Longest name (characters).
pub const MAX_NAME_LEN: usize = 100;

/// Checks that `name` is one safe file-name component: 1 to [`MAX_NAME_LEN`] characters of
/// ASCII letters, digits, `.`, `_`, `+` and `-`, not starting with `.` (so neither `..` nor a
/// hidden file). Path separators, absolute paths, drive letters and control characters are
/// refused. The error says what is wrong, for the caller to put after the key.
pub fn check_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("an empty name".into());
    }
    if name.chars().count() > MAX_NAME_LEN {
        return Err(format!("`{name}` is longer than {MAX_NAME_LEN} characters"));
    }
    if name.starts_with('.') {
        return Err(format!(
            "`{name}` starts with `.` (no `..`, no hidden files)"
        ));
    }
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '+' | '-')))
    {
        return Err(format!(
            "`{}` holds {:?}: names may hold letters, digits, `.`, `_`, `+` and `-` only (no path separators)",
            name.escape_debug(),
            c
        ));
    }
    Ok(())
}

/// `dir/name.ext`, or the reason `name` cannot be a file name in `dir`.
pub fn confined(
    dir: &std::path::Path,
    name: &str,
    ext: &str,
) -> Result<std::path::PathBuf, String> {
    check_name(name)?;
    Ok(dir.join(format!("{name}.{ext}")))
}
