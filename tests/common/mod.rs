//! Helpers shared by the reliability tests.

/// Every number in `v` finite; `null` only at the keys in `nullable` (serde_json writes NaN and
/// ±inf as `null`).
pub fn assert_finite_json(v: &serde_json::Value, path: &str, nullable: &[&str], what: &str) {
    use serde_json::Value;
    match v {
        Value::Null => {
            let leaf = path.rsplit('.').next().unwrap_or(path);
            assert!(
                nullable.contains(&leaf),
                "{what}: {path} is null (NaN or infinite?)"
            );
        }
        Value::Number(n) => {
            let x = n.as_f64().unwrap_or(f64::NAN);
            assert!(x.is_finite(), "{what}: {path} = {n} is not finite");
        }
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                assert_finite_json(item, &format!("{path}[{i}]"), nullable, what);
            }
        }
        Value::Object(map) => {
            for (k, item) in map {
                assert_finite_json(item, &format!("{path}.{k}"), nullable, what);
            }
        }
        Value::Bool(_) | Value::String(_) => {}
    }
}
