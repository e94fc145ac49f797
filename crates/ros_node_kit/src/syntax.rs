//! The syntax of ROS 2 names and node patterns, the way rcl/rmw check it: the leaf that the
//! argument parser, the name resolver and the parameter loader all use (none of them uses the
//! others for it).

/// A name that ROS 2 would reject, with what was wrong.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NameError {
    #[error("invalid {kind} `{name}`: {why}")]
    Invalid { kind: &'static str, name: String, why: String },
}

pub(crate) fn invalid(kind: &'static str, name: &str, why: impl Into<String>) -> NameError {
    NameError::Invalid { kind, name: name.to_owned(), why: why.into() }
}

pub(crate) fn is_token_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// rmw's node-name rule: non-empty, `[A-Za-z0-9_]`, not starting with a digit, ≤ 255 chars.
pub fn validate_node_name(name: &str) -> Result<(), NameError> {
    const KIND: &str = "node name";
    if name.is_empty() {
        return Err(invalid(KIND, name, "must not be empty"));
    }
    if let Some(c) = name.chars().find(|c| !is_token_char(*c)) {
        return Err(invalid(KIND, name, format!("character {c:?} not allowed; allowed: A-Z a-z 0-9 _")));
    }
    if name.starts_with(|c: char| c.is_ascii_digit()) {
        return Err(invalid(KIND, name, "must not start with a digit"));
    }
    if name.len() > 255 {
        return Err(invalid(KIND, name, "longer than 255 characters"));
    }
    Ok(())
}

/// rmw's namespace rule: absolute (`/` or `/a/b`), tokens `[A-Za-z0-9_]` not starting with a
/// digit, no `//`, no trailing `/`.
pub fn validate_namespace(ns: &str) -> Result<(), NameError> {
    const KIND: &str = "namespace";
    if !ns.starts_with('/') {
        return Err(invalid(KIND, ns, "must be absolute (start with '/'), e.g. /rig2"));
    }
    if ns == "/" {
        return Ok(());
    }
    check_absolute_tokens(KIND, ns)
}

/// Tokens of an absolute name (after the leading '/').
pub(crate) fn check_absolute_tokens(kind: &'static str, name: &str) -> Result<(), NameError> {
    if name.ends_with('/') {
        return Err(invalid(kind, name, "must not end with '/'"));
    }
    for tok in name[1..].split('/') {
        if tok.is_empty() {
            return Err(invalid(kind, name, "must not contain '//'"));
        }
        if let Some(c) = tok.chars().find(|c| !is_token_char(*c)) {
            return Err(invalid(kind, name, format!("character {c:?} not allowed; allowed: A-Z a-z 0-9 _ /")));
        }
        if tok.starts_with(|c: char| c.is_ascii_digit()) {
            return Err(invalid(kind, name, format!("token `{tok}` must not start with a digit")));
        }
    }
    if name.len() > 255 {
        return Err(invalid(kind, name, "longer than 255 characters"));
    }
    Ok(())
}

/// rcl's `rcl_validate_topic_name`: the unexpanded form (relative, `~`, `{subst}` allowed).
pub fn validate_topic_name(name: &str) -> Result<(), NameError> {
    const KIND: &str = "topic or service name";
    if name.is_empty() {
        return Err(invalid(KIND, name, "must not be empty"));
    }
    if name.starts_with(|c: char| c.is_ascii_digit()) {
        return Err(invalid(KIND, name, "must not start with a digit"));
    }
    if name.ends_with('/') {
        return Err(invalid(KIND, name, "must not end with '/'"));
    }
    if name.contains("//") {
        return Err(invalid(KIND, name, "must not contain '//'"));
    }
    let mut in_brace = false;
    let mut prev: Option<char> = None;
    for (i, c) in name.char_indices() {
        match c {
            '~' => {
                if i != 0 {
                    return Err(invalid(KIND, name, "'~' is only allowed as the first character"));
                }
                if name.len() > 1 && !name[1..].starts_with('/') {
                    return Err(invalid(KIND, name, "'~' must be followed by '/' (write ~/x, not ~x)"));
                }
            }
            '{' => {
                if in_brace {
                    return Err(invalid(KIND, name, "nested '{'"));
                }
                in_brace = true;
            }
            '}' => {
                if !in_brace {
                    return Err(invalid(KIND, name, "unbalanced '}'"));
                }
                in_brace = false;
            }
            '/' => {
                if in_brace {
                    return Err(invalid(KIND, name, "'/' inside {substitution}"));
                }
            }
            c if is_token_char(c) => {
                if c.is_ascii_digit() && prev == Some('/') && !in_brace {
                    return Err(invalid(KIND, name, "a token must not start with a digit"));
                }
            }
            c => return Err(invalid(KIND, name, format!("character {c:?} not allowed; allowed: A-Z a-z 0-9 _ / ~ {{}}"))),
        }
        prev = Some(c);
    }
    if in_brace {
        return Err(invalid(KIND, name, "unbalanced '{'"));
    }
    Ok(())
}

// ----- node-name patterns -----

/// Checks a params-file node key or `-p` node prefix: namespace tokens and node name must be
/// valid ROS names, or the wildcards `*` (one token) and `**` (any number of tokens).
pub fn validate_node_pattern(p: &str) -> Result<(), String> {
    if p == "/**" || p == "/*" {
        return Ok(());
    }
    let body = p.strip_prefix('/').unwrap_or(p);
    if body.is_empty() || body.ends_with('/') || body.contains("//") {
        return Err(format!("`{p}` is not a node name: empty part or repeated/trailing '/'"));
    }
    for tok in body.split('/') {
        if tok == "*" || tok == "**" {
            continue;
        }
        validate_node_name(tok).map_err(|e| format!("`{p}`: {e}"))?;
    }
    Ok(())
}

/// Does a node key (`/**`, `talker`, `/rig2/talker`, `/**/talker`, `/*/talker`) select the
/// node `fqn`? Same as rclcpp's regex (`/*` → one `/token`, `/**` → any number of them).
pub fn node_pattern_matches(pattern: &str, fqn: &str) -> bool {
    let pat: Vec<&str> = pattern.trim_start_matches('/').split('/').collect();
    let name: Vec<&str> = fqn.trim_start_matches('/').split('/').collect();
    fn go(p: &[&str], n: &[&str]) -> bool {
        match p.split_first() {
            None => n.is_empty(),
            Some((&"**", rest)) => (0..=n.len()).any(|k| go(rest, &n[k..])),
            Some((&"*", rest)) => !n.is_empty() && go(rest, &n[1..]),
            Some((lit, rest)) => n.first() == Some(lit) && go(rest, &n[1..]),
        }
    }
    go(&pat, &name)
}
