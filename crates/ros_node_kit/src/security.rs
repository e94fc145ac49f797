//! DDS Security the SROS2 way: which enclave directory a node's participant is secured with.
//!
//! The rules are rcl's (`rcl/src/rcl/security.c`) and rmw_dds_common's (`get_security_files`):
//! * security is on only when `ROS_SECURITY_ENABLE` is exactly `true`; otherwise nothing below
//!   is read;
//! * the strategy is Enforce only when `ROS_SECURITY_STRATEGY` is exactly `Enforce`; anything
//!   else, unset included, is Permissive;
//! * the enclave is `ROS_SECURITY_ENCLAVE_OVERRIDE` when set and non-empty, else the
//!   `--enclave` ROS argument, else `/`; its directory is
//!   `$ROS_SECURITY_KEYSTORE/enclaves/<enclave without the leading '/'>`;
//! * that directory must exist and hold the six SROS2 files ([`ENCLAVE_FILES`]). Under Enforce
//!   a missing keystore, directory or file stops the node with an error naming it; under
//!   Permissive the node runs unsecured with a warning, as rcl and rmw do.
//!
//! * the enclave's three certificates (`identity_ca.cert.pem`, `cert.pem`,
//!   `permissions_ca.cert.pem`) must be X.509 PEM and valid now (notBefore <= now <= notAfter):
//!   one that is expired, not yet valid or unreadable stops the node at start-up with an error
//!   naming the file, its notBefore and notAfter and the current time, under **both**
//!   strategies. Permissive relaxes only what is *missing* (rcl's rule; rmw then hands what is
//!   present to the security plugins, which fail on it): a present but unusable certificate is
//!   a broken keystore, and running with it (RustDDS 0.15 does not check the dates of its own
//!   identity) or silently without security would hide that from the lab.
//!
//! Secured, the participant authenticates with PKI-DH against `identity_ca.cert.pem`, obeys the
//! signed `governance.p7s` and `permissions.p7s`, and encrypts what the governance says
//! (RustDDS's builtin plugins). Encrypted private keys are not supported (neither RustDDS nor
//! sros2 makes them), so the key password is always empty.

use std::path::{Path, PathBuf};

/// The files an SROS2 enclave must hold (rmw_dds_common's names; RustDDS's
/// `DomainParticipantSecurityConfigFiles::with_ros_default_names` reads exactly these).
pub const ENCLAVE_FILES: [&str; 6] =
    ["identity_ca.cert.pem", "cert.pem", "key.pem", "permissions_ca.cert.pem", "governance.p7s", "permissions.p7s"];

/// `ROS_SECURITY_STRATEGY`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strategy {
    /// Any problem with the keystore stops the node.
    Enforce,
    /// A missing keystore, enclave or file runs the node unsecured, with a warning (a present
    /// but invalid certificate still stops it).
    Permissive,
}

/// The `ROS_SECURITY_*` variables, read but not yet resolved against an enclave name.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct SecurityEnv {
    /// `ROS_SECURITY_ENABLE=true`.
    pub enabled: bool,
    /// `ROS_SECURITY_STRATEGY=Enforce`.
    pub enforce: bool,
    /// `ROS_SECURITY_KEYSTORE`, when set and non-empty.
    pub keystore: Option<PathBuf>,
    /// `ROS_SECURITY_ENCLAVE_OVERRIDE`, when set and non-empty.
    pub enclave_override: Option<String>,
}

/// A node that must not start: Enforce could not find what it needs, or (either strategy) a
/// certificate of the enclave is unreadable or out of its validity.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SecurityError {
    #[error(
        "SECURITY ERROR: ROS_SECURITY_ENABLE=true and ROS_SECURITY_STRATEGY=Enforce, but ROS_SECURITY_KEYSTORE is \
         unset or empty (set it to an SROS2 keystore: launch-scripts/make-keystore.sh makes one)"
    )]
    NoKeystore,
    #[error("SECURITY ERROR: enclave {enclave:?}: directory '{dir}' does not exist (ROS_SECURITY_STRATEGY=Enforce)")]
    NoEnclave { enclave: String, dir: String },
    #[error("SECURITY ERROR: enclave {enclave:?}: couldn't find all security files: '{file}' is missing (ROS_SECURITY_STRATEGY=Enforce)")]
    MissingFile { enclave: String, file: String },
    #[error("SECURITY ERROR: {var}={value:?} is not a valid enclave name: {why}")]
    BadEnclave { var: &'static str, value: String, why: String },
    #[error("SECURITY ERROR: ROS_SECURITY_ENABLE=true, but this build of ros_node_kit has no `security` feature")]
    NotBuilt,
    #[error(
        "SECURITY ERROR: enclave {enclave:?}: '{file}': the certificate is {state} (notBefore {}, notAfter {}, now {}); \
         ROS_SECURITY_STRATEGY={}{}",
        iso_utc(*not_before),
        iso_utc(*not_after),
        iso_utc(*now),
        strategy.name(),
        strategy.certificate_note()
    )]
    CertificateTime {
        enclave: String,
        file: String,
        /// "expired" or "not yet valid".
        state: &'static str,
        /// Unix times.
        not_before: i64,
        not_after: i64,
        now: i64,
        strategy: Strategy,
    },
    #[error("SECURITY ERROR: enclave {enclave:?}: '{file}': not a readable X.509 PEM certificate: {why}; ROS_SECURITY_STRATEGY={}{}", strategy.name(), strategy.certificate_note())]
    BadCertificate { enclave: String, file: String, why: String, strategy: Strategy },
}

/// The enclave's certificates whose validity is checked before the participant is made.
pub const CERTIFICATE_FILES: [&str; 3] = ["identity_ca.cert.pem", "cert.pem", "permissions_ca.cert.pem"];

impl Strategy {
    fn name(self) -> &'static str {
        match self {
            Strategy::Enforce => "Enforce",
            Strategy::Permissive => "Permissive",
        }
    }

    fn certificate_note(self) -> &'static str {
        match self {
            Strategy::Enforce => "",
            Strategy::Permissive => " (Permissive relaxes only missing files: a present certificate must be valid)",
        }
    }
}

/// `YYYY-MM-DDTHH:MM:SSZ` of Unix time `t` (proleptic Gregorian, UTC).
pub fn iso_utc(t: i64) -> String {
    let (days, secs) = (t.div_euclid(86_400), t.rem_euclid(86_400));
    // Howard Hinnant's civil_from_days.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", secs / 3600, secs / 60 % 60, secs % 60)
}

/// notBefore and notAfter of the first certificate of a PEM file, as Unix times.
#[cfg(feature = "security")]
pub fn certificate_validity(pem: &[u8]) -> Result<(i64, i64), String> {
    let cert = openssl::x509::X509::from_pem(pem).map_err(|e| e.to_string())?;
    let epoch = openssl::asn1::Asn1Time::from_unix(0).map_err(|e| e.to_string())?;
    let unix = |t: &openssl::asn1::Asn1TimeRef| -> Result<i64, String> {
        let d = epoch.diff(t).map_err(|e| e.to_string())?;
        Ok(i64::from(d.days) * 86_400 + i64::from(d.secs))
    };
    Ok((unix(cert.not_before())?, unix(cert.not_after())?))
}

/// Refuses an enclave whose certificate is unreadable or not valid at Unix time `now`.
#[cfg(feature = "security")]
fn check_certificates(name: &str, dir: &Path, strategy: Strategy, now: i64) -> Result<(), SecurityError> {
    for f in CERTIFICATE_FILES {
        let path = dir.join(f);
        let file = path.display().to_string();
        let bad = |why: String| SecurityError::BadCertificate { enclave: name.into(), file: file.clone(), why, strategy };
        // A certificate is a few KiB: more than 1 MiB is not one (and is not read whole).
        let mut pem = Vec::new();
        use std::io::Read;
        std::fs::File::open(&path).and_then(|f| f.take(1 << 20).read_to_end(&mut pem)).map_err(|e| bad(e.to_string()))?;
        let (not_before, not_after) = certificate_validity(&pem).map_err(bad)?;
        let state = if now > not_after {
            "expired"
        } else if now < not_before {
            "not yet valid"
        } else {
            continue;
        };
        return Err(SecurityError::CertificateTime { enclave: name.into(), file, state, not_before, not_after, now, strategy });
    }
    Ok(())
}

#[cfg(feature = "security")]
fn unix_now() -> i64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs() as i64)
}

/// What the participant is built with: the enclave and its directory, or nothing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Enclave {
    /// The enclave name, `/seat_testbed/seat_plant_node`.
    pub name: String,
    pub dir: PathBuf,
    pub strategy: Strategy,
}

impl SecurityEnv {
    pub fn from_lookup(get: impl Fn(&str) -> Option<String>) -> SecurityEnv {
        let non_empty = |k: &str| get(k).filter(|v| !v.is_empty());
        SecurityEnv {
            enabled: get("ROS_SECURITY_ENABLE").as_deref() == Some("true"),
            enforce: get("ROS_SECURITY_STRATEGY").as_deref() == Some("Enforce"),
            keystore: non_empty("ROS_SECURITY_KEYSTORE").map(PathBuf::from),
            enclave_override: non_empty("ROS_SECURITY_ENCLAVE_OVERRIDE"),
        }
    }

    pub fn strategy(&self) -> Strategy {
        if self.enforce {
            Strategy::Enforce
        } else {
            Strategy::Permissive
        }
    }

    /// The enclave this node is secured with, `None` when it runs unsecured; `warnings` gets
    /// what Permissive let through. `enclave_arg` is the `--enclave` ROS argument.
    pub fn resolve(&self, enclave_arg: Option<&str>, warnings: &mut Vec<String>) -> Result<Option<Enclave>, SecurityError> {
        if !self.enabled {
            return Ok(None);
        }
        let name = match &self.enclave_override {
            Some(o) => {
                crate::syntax::validate_namespace(o).map_err(|e| SecurityError::BadEnclave {
                    var: "ROS_SECURITY_ENCLAVE_OVERRIDE",
                    value: o.clone(),
                    why: e.to_string(),
                })?;
                o.clone()
            }
            None => enclave_arg.unwrap_or("/").to_owned(),
        };
        let strategy = self.strategy();
        let permissive = |warnings: &mut Vec<String>, why: String| {
            warnings.push(format!("{why}; ROS_SECURITY_STRATEGY is not Enforce, so this node runs WITHOUT security"));
            Ok(None)
        };
        let Some(keystore) = &self.keystore else {
            return match strategy {
                Strategy::Enforce => Err(SecurityError::NoKeystore),
                Strategy::Permissive => permissive(warnings, "ROS_SECURITY_ENABLE=true but ROS_SECURITY_KEYSTORE is unset".into()),
            };
        };
        let dir = enclave_dir(keystore, &name);
        if !dir.is_dir() {
            let dir = dir.display().to_string();
            return match strategy {
                Strategy::Enforce => Err(SecurityError::NoEnclave { enclave: name, dir }),
                Strategy::Permissive => permissive(warnings, format!("enclave {name:?}: directory '{dir}' does not exist")),
            };
        }
        if let Some(missing) = ENCLAVE_FILES.iter().map(|f| dir.join(f)).find(|p| !p.is_file()) {
            let file = missing.display().to_string();
            return match strategy {
                Strategy::Enforce => Err(SecurityError::MissingFile { enclave: name, file }),
                Strategy::Permissive => permissive(warnings, format!("enclave {name:?}: '{file}' is missing")),
            };
        }
        if !cfg!(feature = "security") {
            return Err(SecurityError::NotBuilt);
        }
        #[cfg(feature = "security")]
        check_certificates(&name, &dir, strategy, unix_now())?;
        Ok(Some(Enclave { name, dir, strategy }))
    }
}

/// `$KEYSTORE/enclaves` for `/`, else `$KEYSTORE/enclaves/<enclave without the leading '/'>`.
pub fn enclave_dir(keystore: &Path, enclave: &str) -> PathBuf {
    let rel = enclave.trim_start_matches('/');
    let base = keystore.join("enclaves");
    if rel.is_empty() {
        base
    } else {
        base.join(rel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn sec(vars: &[(&str, &str)]) -> SecurityEnv {
        let m: HashMap<String, String> = vars.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
        SecurityEnv::from_lookup(|k| m.get(k).cloned())
    }

    /// A keystore with one complete enclave, `/lab/plant`, and one missing `permissions.p7s`.
    fn keystore() -> PathBuf {
        let root = std::env::temp_dir().join(format!("ros_node_kit_ks_{}", std::process::id()));
        for (enclave, skip) in [("lab/plant", None), ("lab/broken", Some("permissions.p7s"))] {
            let d = root.join("enclaves").join(enclave);
            std::fs::create_dir_all(&d).unwrap();
            for f in ENCLAVE_FILES.iter().filter(|f| Some(**f) != skip) {
                let valid = cfg!(feature = "security") && CERTIFICATE_FILES.contains(f);
                std::fs::write(
                    d.join(f),
                    if valid { pem_cert(unix_now_for_tests() - 86_400, unix_now_for_tests() + 86_400) } else { b"x".to_vec() },
                )
                .unwrap();
            }
        }
        root
    }

    #[test]
    fn off_unless_exactly_true() {
        let mut w = Vec::new();
        for v in ["", "1", "TRUE", "True", "yes"] {
            let s = sec(&[("ROS_SECURITY_ENABLE", v), ("ROS_SECURITY_STRATEGY", "Enforce")]);
            assert!(!s.enabled, "{v}");
            assert_eq!(s.resolve(Some("/x"), &mut w), Ok(None));
        }
        assert!(w.is_empty());
        assert_eq!(sec(&[("ROS_SECURITY_STRATEGY", "enforce")]).strategy(), Strategy::Permissive);
        assert_eq!(sec(&[]).strategy(), Strategy::Permissive);
    }

    #[test]
    fn enclave_dir_layout() {
        let ks = Path::new("/ks");
        assert_eq!(enclave_dir(ks, "/"), PathBuf::from("/ks/enclaves"));
        assert_eq!(enclave_dir(ks, "/seat_testbed/seat_plant_node"), PathBuf::from("/ks/enclaves/seat_testbed/seat_plant_node"));
    }

    #[test]
    fn override_wins_over_argument() {
        let ks = keystore();
        let ksv = ks.to_str().unwrap();
        let base = [("ROS_SECURITY_ENABLE", "true"), ("ROS_SECURITY_STRATEGY", "Enforce"), ("ROS_SECURITY_KEYSTORE", ksv)];
        let mut w = Vec::new();
        let got = sec(&base).resolve(Some("/lab/plant"), &mut w).unwrap().unwrap();
        assert_eq!((got.name.as_str(), got.strategy), ("/lab/plant", Strategy::Enforce));
        assert_eq!(got.dir, ks.join("enclaves/lab/plant"));
        let mut with_override = base.to_vec();
        with_override.push(("ROS_SECURITY_ENCLAVE_OVERRIDE", "/lab/nope"));
        let e = sec(&with_override).resolve(Some("/lab/plant"), &mut w).unwrap_err();
        assert!(matches!(&e, SecurityError::NoEnclave { enclave, .. } if enclave == "/lab/nope"), "{e}");
        assert!(e.to_string().contains("does not exist"), "{e}");
        with_override.push(("ROS_SECURITY_ENCLAVE_OVERRIDE", "not/absolute"));
        let e = sec(&with_override).resolve(None, &mut w).unwrap_err();
        assert!(matches!(e, SecurityError::BadEnclave { var: "ROS_SECURITY_ENCLAVE_OVERRIDE", .. }), "{e}");
        assert!(w.is_empty());
    }

    #[test]
    fn enforce_refuses_what_permissive_lets_through() {
        let ks = keystore();
        let ksv = ks.to_str().unwrap();
        let mut w = Vec::new();
        // No keystore at all.
        let e = sec(&[("ROS_SECURITY_ENABLE", "true"), ("ROS_SECURITY_STRATEGY", "Enforce")]).resolve(None, &mut w);
        assert_eq!(e, Err(SecurityError::NoKeystore));
        assert_eq!(sec(&[("ROS_SECURITY_ENABLE", "true")]).resolve(None, &mut w), Ok(None));
        assert_eq!(w.len(), 1, "{w:?}");
        // A missing file names it.
        for (strategy, expect_err) in [("Enforce", true), ("Permissive", false)] {
            let s = sec(&[("ROS_SECURITY_ENABLE", "true"), ("ROS_SECURITY_STRATEGY", strategy), ("ROS_SECURITY_KEYSTORE", ksv)]);
            let mut w = Vec::new();
            let r = s.resolve(Some("/lab/broken"), &mut w);
            if expect_err {
                let e = r.unwrap_err().to_string();
                assert!(e.contains("permissions.p7s") && e.contains("/lab/broken"), "{e}");
                assert!(w.is_empty());
            } else {
                assert_eq!(r, Ok(None));
                assert!(w[0].contains("permissions.p7s") && w[0].contains("WITHOUT security"), "{w:?}");
            }
            // The keystore's root enclave `/` has no files here either.
            assert_eq!(s.resolve(None, &mut w).is_err(), expect_err);
        }
    }

    fn unix_now_for_tests() -> i64 {
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_secs() as i64
    }

    /// A self-signed P-256 certificate valid from `not_before` to `not_after` (Unix times).
    #[cfg(feature = "security")]
    fn pem_cert(not_before: i64, not_after: i64) -> Vec<u8> {
        use openssl::{asn1::Asn1Time, ec, hash::MessageDigest, nid::Nid, pkey::PKey, x509};
        let key = PKey::from_ec_key(ec::EcKey::generate(&ec::EcGroup::from_curve_name(Nid::X9_62_PRIME256V1).unwrap()).unwrap()).unwrap();
        let mut name = x509::X509NameBuilder::new().unwrap();
        name.append_entry_by_text("CN", "test").unwrap();
        let name = name.build();
        let mut b = x509::X509Builder::new().unwrap();
        b.set_version(2).unwrap();
        b.set_subject_name(&name).unwrap();
        b.set_issuer_name(&name).unwrap();
        b.set_pubkey(&key).unwrap();
        b.set_not_before(&Asn1Time::from_unix(not_before).unwrap()).unwrap();
        b.set_not_after(&Asn1Time::from_unix(not_after).unwrap()).unwrap();
        b.sign(&key, MessageDigest::sha256()).unwrap();
        b.build().to_pem().unwrap()
    }

    #[cfg(not(feature = "security"))]
    fn pem_cert(_: i64, _: i64) -> Vec<u8> {
        b"x".to_vec()
    }

    #[test]
    fn iso_utc_is_the_calendar() {
        assert_eq!(iso_utc(0), "1970-01-01T00:00:00Z");
        assert_eq!(iso_utc(951_782_400), "2000-02-29T00:00:00Z");
        assert_eq!(iso_utc(1_609_459_199), "2020-12-31T23:59:59Z");
        assert_eq!(iso_utc(2_524_608_000), "2050-01-01T00:00:00Z");
        assert_eq!(iso_utc(-1), "1969-12-31T23:59:59Z");
    }

    #[cfg(feature = "security")]
    #[test]
    fn a_certificate_out_of_its_validity_stops_the_node_under_both_strategies() {
        let (y2020, y2021, y2040) = (1_577_836_800, 1_609_459_200, 2_208_988_800);
        let root = std::env::temp_dir().join(format!("ros_node_kit_certs_{}", std::process::id()));
        let dir = root.join("enclaves/lab/plant");
        std::fs::create_dir_all(&dir).unwrap();
        let valid = pem_cert(unix_now_for_tests() - 60, unix_now_for_tests() + 3600);
        for f in ENCLAVE_FILES {
            std::fs::write(dir.join(f), if CERTIFICATE_FILES.contains(&f) { valid.clone() } else { b"x".to_vec() }).unwrap();
        }
        let ksv = root.to_str().unwrap();
        let resolve = |strategy: &str| {
            let s = sec(&[("ROS_SECURITY_ENABLE", "true"), ("ROS_SECURITY_STRATEGY", strategy), ("ROS_SECURITY_KEYSTORE", ksv)]);
            s.resolve(Some("/lab/plant"), &mut Vec::new())
        };
        assert!(resolve("Enforce").unwrap().is_some());
        for (file, pem, state, dates) in [
            ("cert.pem", pem_cert(y2020, y2021), "expired", "notBefore 2020-01-01T00:00:00Z, notAfter 2021-01-01T00:00:00Z"),
            (
                "identity_ca.cert.pem",
                pem_cert(y2040, y2040 + 86_400),
                "not yet valid",
                "notBefore 2040-01-01T00:00:00Z, notAfter 2040-01-02T00:00:00Z",
            ),
            ("permissions_ca.cert.pem", pem_cert(y2020, y2021), "expired", "notAfter 2021-01-01T00:00:00Z"),
        ] {
            std::fs::write(dir.join(file), &pem).unwrap();
            for strategy in ["Enforce", "Permissive"] {
                let e = resolve(strategy).unwrap_err();
                assert!(matches!(e, SecurityError::CertificateTime { .. }), "{e}");
                let e = e.to_string();
                let want = format!("'{}': the certificate is {state} (", dir.join(file).display());
                assert!(
                    e.contains(&want) && e.contains(dates) && e.contains(", now 20") && e.contains(&format!("STRATEGY={strategy}")),
                    "{e}"
                );
                assert_eq!(e.contains("Permissive relaxes only missing files"), strategy == "Permissive", "{e}");
            }
            std::fs::write(dir.join(file), &valid).unwrap();
        }
        // The boundaries: valid at notBefore and at notAfter, not a second outside.
        let pem = pem_cert(y2020, y2021);
        for f in CERTIFICATE_FILES {
            std::fs::write(dir.join(f), &pem).unwrap();
        }
        for (now, ok) in [(y2020 - 1, false), (y2020, true), (y2021, true), (y2021 + 1, false)] {
            assert_eq!(check_certificates("/lab/plant", &dir, Strategy::Enforce, now).is_ok(), ok, "{now}");
        }
        // Not a certificate at all.
        for f in CERTIFICATE_FILES {
            std::fs::write(dir.join(f), &valid).unwrap();
        }
        std::fs::write(dir.join("cert.pem"), b"-----BEGIN CERTIFICATE-----\nAAAA\n-----END CERTIFICATE-----\n").unwrap();
        let e = resolve("Permissive").unwrap_err().to_string();
        assert!(e.contains("cert.pem': not a readable X.509 PEM certificate") && e.contains("Permissive relaxes"), "{e}");
    }
}
