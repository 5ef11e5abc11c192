//! The house rule, checked: each room of the core uses only the rooms below it.
//!
//! The rooms from the ground up; a room may name `crate::<room>` only for rooms earlier in
//! [`FLOORS`]. The test reads every source file (test modules included, comments excluded), so
//! an upward use or a cycle fails `cargo test` with the offending file and line. The binding
//! (`python`) names only the facade [`crate::api`], never a room directly.

/// The rooms in order, ground floor first. `python` (the binding) and `lib` sit on top.
pub const FLOORS: &[&str] = &[
    "error",
    "cancel",
    "limits",
    "memory",
    "scalar",
    "dual",
    "series",
    "jet",
    "batch",
    "shape",
    "quadrature",
    "fluid",
    "model",
    "mass",
    "gait",
    "integrate",
    "dynamics",
    "flow",
    "geometry",
    "paper",
    "control",
    "design",
    "spatial",
    "api",
    "python",
    "lib",
];

/// `(room, used room, file, line)` for every `crate::<room>` named in code (not comments).
fn uses(src: &std::path::Path) -> Vec<(String, String, String, usize)> {
    let mut out = vec![];
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("readable source directory") {
            let path = entry.expect("directory entry").path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().and_then(|e| e.to_str()) != Some("rs") {
                continue;
            }
            let rel = path.strip_prefix(src).expect("inside the source tree");
            let first = rel.components().next().expect("a file").as_os_str();
            let room = first.to_string_lossy().trim_end_matches(".rs").to_string();
            let text = std::fs::read_to_string(&path).expect("readable source file");
            for (k, line) in text.lines().enumerate() {
                let code = line.split("//").next().unwrap_or("");
                let mut rest = code;
                while let Some(at) = rest.find("crate::") {
                    rest = &rest[at + 7..];
                    let name: String = rest
                        .chars()
                        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                        .collect();
                    if !name.is_empty() && name != room {
                        out.push((room.clone(), name, rel.display().to_string(), k + 1));
                    }
                }
            }
        }
    }
    out
}

/// The rooms a front end may name: only the facade.
const FRONT_ENDS: &[&str] = &["python"];

/// The edges that break the order: a room naming itself above, a room not in [`FLOORS`], or a
/// front end naming a room past the facade.
fn violations(edges: &[(String, String, String, usize)]) -> Vec<String> {
    let floor = |r: &str| FLOORS.iter().position(|f| *f == r);
    let mut bad = vec![];
    for (a, b, file, line) in edges {
        if FRONT_ENDS.contains(&a.as_str()) && b != "api" {
            bad.push(format!(
                "{file}:{line}: {a} uses {b}; a front end names only the facade (api)"
            ));
            continue;
        }
        match (floor(a), floor(b)) {
            (Some(i), Some(j)) if j < i => {}
            (Some(_), Some(_)) => bad.push(format!("{file}:{line}: {a} uses {b}, a room above it")),
            _ => bad.push(format!("{file}:{line}: {a} -> {b}: a room not in FLOORS")),
        }
    }
    bad
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_room_uses_only_the_rooms_below_it() {
        let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("rust/src");
        let edges = uses(&src);
        assert!(edges.len() > 100, "read only {} uses", edges.len());
        let bad = violations(&edges);
        assert!(bad.is_empty(), "{}", bad.join("\n"));
    }

    #[test]
    fn an_upward_use_is_caught() {
        let up = vec![("shape".into(), "fluid".into(), "shape/x.rs".into(), 3)];
        assert_eq!(violations(&up).len(), 1);
        let cycle = vec![
            ("mass".into(), "model".into(), "mass/a.rs".into(), 1),
            ("model".into(), "mass".into(), "model.rs".into(), 2),
        ];
        assert_eq!(violations(&cycle).len(), 1);
        let down = vec![("mass".into(), "model".into(), "mass/a.rs".into(), 1)];
        assert!(violations(&down).is_empty());
        let past = vec![("python".into(), "mass".into(), "python/a.rs".into(), 1)];
        assert_eq!(violations(&past).len(), 1);
        let facade = vec![("python".into(), "api".into(), "python/a.rs".into(), 1)];
        assert!(violations(&facade).is_empty());
    }
}
