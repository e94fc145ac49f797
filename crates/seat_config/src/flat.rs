//! The configuration as flat dotted keys (`pelvis.mass` = 29.0), so that every model parameter
//! can be a ROS parameter (`model.pelvis.mass`) while the typed tree stays the one source of
//! truth: values are read back through the same serde path and validation as a TOML file.

use serde_json::{Map, Value};

use crate::{ConfigError, ModelConfig};

impl ModelConfig {
    /// Every leaf as (dotted key, value): numbers, strings (enum names), arrays of numbers.
    pub fn flatten(&self) -> Vec<(String, Value)> {
        let mut out = Vec::new();
        let tree = serde_json::to_value(self).expect("config serialises");
        walk("", &tree, &mut out);
        out
    }

    /// `self` with the given dotted keys replaced, validated. Unknown keys and wrong types are
    /// refused with the key named.
    pub fn with_overrides(&self, entries: &[(String, Value)]) -> Result<ModelConfig, ConfigError> {
        let mut tree = serde_json::to_value(self).expect("config serialises");
        for (key, value) in entries {
            let mut node = &mut tree;
            let parts: Vec<&str> = key.split('.').collect();
            for (i, part) in parts.iter().enumerate() {
                let obj = node.as_object_mut().ok_or_else(|| ConfigError::Parse(format!("unknown key `{key}`")))?;
                if !obj.contains_key(*part) {
                    return Err(ConfigError::Parse(format!("unknown key `{key}`")));
                }
                if i + 1 == parts.len() {
                    obj.insert(part.to_string(), value.clone());
                    break;
                }
                node = obj.get_mut(*part).unwrap();
            }
        }
        let cfg: ModelConfig = serde_json::from_value(tree).map_err(|e| {
            let keys: Vec<&str> = entries.iter().map(|(k, _)| k.as_str()).collect();
            ConfigError::Parse(format!("{e} (setting {})", keys.join(", ")))
        })?;
        cfg.validate()?;
        Ok(cfg)
    }
}

fn walk(prefix: &str, v: &Value, out: &mut Vec<(String, Value)>) {
    match v {
        Value::Object(map) => {
            let map: &Map<String, Value> = map;
            for (k, child) in map {
                let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                walk(&key, child, out);
            }
        }
        leaf => out.push((prefix.to_string(), leaf.clone())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flatten_and_override_round_trip() {
        let c = ModelConfig::default();
        let flat = c.flatten();
        assert!(flat.iter().any(|(k, v)| k == "pelvis.mass" && v.as_f64() == Some(29.0)));
        assert!(flat.iter().any(|(k, v)| k == "upper_torso.k3_reading" && v.as_str() == Some("stretch_secant")));
        assert!(flat.iter().any(|(k, v)| k == "upper_torso.k3_stiff" && v.as_array().map(|a| a.len()) == Some(3)));
        assert_eq!(c.with_overrides(&flat).unwrap(), c);
        let c2 = c.with_overrides(&[("pelvis.mass".into(), serde_json::json!(30))]).unwrap();
        assert_eq!(c2.pelvis.mass, 30.0);
    }

    #[test]
    fn overrides_name_bad_keys_and_values() {
        let c = ModelConfig::default();
        let e = c.with_overrides(&[("pelvis.mas".into(), serde_json::json!(1.0))]).unwrap_err().to_string();
        assert!(e.contains("pelvis.mas"), "{e}");
        let e = c.with_overrides(&[("head.mass".into(), serde_json::json!(-2.0))]).unwrap_err().to_string();
        assert!(e.contains("head.mass") && e.contains("> 0"), "{e}");
        let e = c.with_overrides(&[("upper_torso.k3_reading".into(), serde_json::json!("sideways"))]).unwrap_err().to_string();
        assert!(e.contains("upper_torso.k3_reading"), "{e}");
    }
}
