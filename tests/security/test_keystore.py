"""launch-scripts/make-keystore.sh: the SROS2 keystore it makes, checked with openssl.

    .venv/bin/python -m pytest tests/security

No DDS runs here: every check is openssl or XML on files. What is checked:

- the layout and symlinks of `ros2 security create_keystore` + `create_enclave` (sros2 0.13,
  Jazzy), the CA and identity certificates' algorithm and extensions as sros2 makes them;
- each enclave certificate verifies against the identity CA (and not against another
  keystore's CA), its key is the certificate's, PKCS#8 as RustDDS requires, and its CN is the
  enclave name as a UTF8String (RustDDS matches the grant's subject_name by DER equality);
- every .p7s verifies against the permissions CA, its content is the .xml beside it, it is
  signed ecdsa-with-SHA256 over SHA-256 (the only combination RustDDS 0.15 accepts), and a
  tampered copy does not verify;
- each grant's subject_name is its certificate's subject and its validity the certificate's;
- the plant may publish rt/seat/state and subscribe rt/seat/yield_force_command but not publish
  the command; the controller the reverse (evaluated with DDS Security's rules: fnmatch
  patterns, first matching rule, default DENY);
- governance: the protection kinds and the rules that cover the control loop in any namespace;
- the XML against the DDS Security schema: always the element structure and value types of
  the XSDs (coded below); also full XSD validation when the schemas and a validator are here
  (DDS_SECURITY_XSD_DIR, or an installed sros2's policy/schemas/dds; xmllint or lxml),
  skipped otherwise;
- the script refuses to overwrite, --force replaces only a keystore, bad arguments fail.
"""

from __future__ import annotations

import fnmatch
import glob
import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET
from datetime import datetime, timezone
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "launch-scripts" / "make-keystore.sh"
DOMAIN = 17
PLANT = "/seat_testbed/seat_plant_node"
CONTROLLER = "/seat_testbed/mr_controller_node"
MONITOR = "/seat_testbed/monitor"
ENCLAVES = (PLANT, CONTROLLER, MONITOR)

pytestmark = pytest.mark.skipif(shutil.which("openssl") is None, reason="openssl is not installed")


def run(*args: str | Path, check: bool = True, **kw) -> subprocess.CompletedProcess:
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, check=check, **kw)


def make(ks: Path, *opts: str, check: bool = True) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "ROS_DOMAIN_ID"}
    return run("bash", SCRIPT, ks, *opts, check=check, env=env)


def openssl(*args: str | Path, check: bool = True, **kw) -> subprocess.CompletedProcess:
    return run("openssl", *args, check=check, **kw)


@pytest.fixture(scope="module")
def made(tmp_path_factory) -> tuple[Path, str]:
    ks = tmp_path_factory.mktemp("ks") / "keystore"
    out = make(ks, "--domain", str(DOMAIN))
    return ks, out.stdout


@pytest.fixture(scope="module")
def ks(made) -> Path:
    return made[0]


def enclave_dir(ks: Path, enclave: str) -> Path:
    return ks / "enclaves" / enclave.lstrip("/")


def cert_text(path: Path) -> str:
    return openssl("x509", "-in", path, "-noout", "-text").stdout


def subject(path: Path) -> str:
    return openssl("x509", "-in", path, "-noout", "-subject", "-nameopt", "RFC2253").stdout.strip().removeprefix("subject=")


def cert_dates(path: Path) -> tuple[datetime, datetime]:
    out = openssl("x509", "-in", path, "-noout", "-startdate", "-enddate").stdout
    d = dict(line.split("=", 1) for line in out.strip().splitlines())
    parse = lambda s: datetime.strptime(s, "%b %d %H:%M:%S %Y GMT").replace(tzinfo=timezone.utc)  # noqa: E731
    return parse(d["notBefore"]), parse(d["notAfter"])


def smime_content(p7s: Path, ca: Path) -> str:
    """Verifies `p7s` against `ca` and returns the signed text (MIME header stripped, LF)."""
    out = openssl("smime", "-verify", "-text", "-CAfile", ca, "-in", p7s, check=False)
    assert out.returncode == 0, f"{p7s} does not verify against {ca}: {out.stderr}"
    assert "Verification successful" in out.stderr
    return out.stdout.replace("\r\n", "\n")


# ---- layout --------------------------------------------------------------------------------


def test_layout_is_sros2s(ks: Path, made):
    links = {
        "public/identity_ca.cert.pem": "ca.cert.pem",
        "public/permissions_ca.cert.pem": "ca.cert.pem",
        "private/identity_ca.key.pem": "ca.key.pem",
        "private/permissions_ca.key.pem": "ca.key.pem",
    }
    files = {"public/ca.cert.pem", "private/ca.key.pem", "enclaves/governance.xml", "enclaves/governance.p7s"}
    for e in ENCLAVES:
        d = "enclaves/" + e.lstrip("/")
        files |= {f"{d}/{f}" for f in ("key.pem", "cert.pem", "permissions.xml", "permissions.p7s")}
        links[f"{d}/governance.p7s"] = "../../governance.p7s"
        links[f"{d}/identity_ca.cert.pem"] = "../../../public/identity_ca.cert.pem"
        links[f"{d}/permissions_ca.cert.pem"] = "../../../public/permissions_ca.cert.pem"
    found = {str(p.relative_to(ks)) for p in ks.rglob("*") if p.is_file() or p.is_symlink()}
    assert found == files | set(links)
    for f in files:
        assert (ks / f).is_file() and not (ks / f).is_symlink(), f
    for link, target in links.items():
        assert os.readlink(ks / link) == target, link  # relative, as sros2's create_symlink
        assert (ks / link).resolve().is_file(), link
    # The script says what it made.
    out = made[1]
    for f in files:
        assert f in out
    assert PLANT in out and CONTROLLER in out


def test_private_keys_are_pkcs8_and_private(ks: Path):
    keys = [ks / "private/ca.key.pem"] + [enclave_dir(ks, e) / "key.pem" for e in ENCLAVES]
    for k in keys:
        # RustDDS 0.15 reads only unencrypted PKCS#8 ("BEGIN PRIVATE KEY"), as sros2 writes.
        assert k.read_text().startswith("-----BEGIN PRIVATE KEY-----\n"), k
        assert k.stat().st_mode & 0o077 == 0, f"{k} is readable by others"
        assert "ASN1 OID: prime256v1" in openssl("pkey", "-in", k, "-noout", "-text").stdout
    assert (ks / "private").stat().st_mode & 0o077 == 0


# ---- certificates --------------------------------------------------------------------------


def extensions(text: str) -> list[str]:
    block = text.split("X509v3 extensions:", 1)[1].split("Signature Algorithm:", 1)[0]
    return re.findall(r"^\s{12}(X509v3 [^:]+):", block, re.M)


def test_ca_is_sros2s(ks: Path):
    ca = ks / "public/ca.cert.pem"
    t = cert_text(ca)
    assert subject(ca) == "CN=sros2CA"
    assert "Issuer: CN = sros2CA" in t
    assert "ASN1 OID: prime256v1" in t and "Signature Algorithm: ecdsa-with-SHA256" in t
    assert re.search(r"X509v3 Basic Constraints: critical\n\s+CA:TRUE, pathlen:1", t)
    assert extensions(t) == ["X509v3 Basic Constraints"]
    # Self-signed: it verifies against itself.
    assert openssl("verify", "-CAfile", ca, ca).stdout.strip() == f"{ca}: OK"
    not_before, not_after = cert_dates(ca)
    now = datetime.now(timezone.utc)
    assert not_before < now and (now - not_before).total_seconds() > 20 * 3600  # a day back
    assert 3649 <= (not_after - now).days <= 3650


@pytest.mark.parametrize("enclave", ENCLAVES)
def test_enclave_cert_verifies_against_the_identity_ca(ks: Path, enclave: str):
    cert = enclave_dir(ks, enclave) / "cert.pem"
    for ca in (ks / "public/identity_ca.cert.pem", enclave_dir(ks, enclave) / "identity_ca.cert.pem"):
        out = openssl("verify", "-CAfile", ca, cert)
        assert out.stdout.strip() == f"{cert}: OK"
    t = cert_text(cert)
    assert "Issuer: CN = sros2CA" in t and "ASN1 OID: prime256v1" in t
    assert "Signature Algorithm: ecdsa-with-SHA256" in t
    assert re.search(r"X509v3 Basic Constraints: \n\s+CA:FALSE", t)
    assert extensions(t) == ["X509v3 Basic Constraints"]
    # The key is this certificate's.
    key = enclave_dir(ks, enclave) / "key.pem"
    assert openssl("pkey", "-in", key, "-pubout").stdout == openssl("x509", "-in", cert, "-noout", "-pubkey").stdout


@pytest.mark.parametrize("enclave", ENCLAVES)
def test_enclave_cert_subject_is_the_enclave_name_as_utf8string(ks: Path, enclave: str):
    cert = enclave_dir(ks, enclave) / "cert.pem"
    assert subject(cert) == f"CN={enclave}"
    # RustDDS compares the grant's subject_name, parsed to DER with a UTF8String value, with the
    # certificate's subject byte for byte: a PrintableString CN would never match.
    asn1 = openssl("asn1parse", "-in", cert).stdout
    assert re.search(rf"UTF8STRING\s+:{re.escape(enclave)}$", asn1, re.M), asn1


def test_another_keystores_cert_does_not_verify(ks: Path, tmp_path: Path):
    other = tmp_path / "other"
    make(other, "--domain", str(DOMAIN))
    foreign = enclave_dir(other, PLANT) / "cert.pem"
    out = openssl("verify", "-CAfile", ks / "public/identity_ca.cert.pem", foreign, check=False)
    assert out.returncode != 0


# ---- signed documents ----------------------------------------------------------------------


def signed_docs(ks: Path) -> list[tuple[Path, Path]]:
    docs = [(ks / "enclaves/governance.p7s", ks / "enclaves/governance.xml")]
    for e in ENCLAVES:
        d = enclave_dir(ks, e)
        docs += [(d / "permissions.p7s", d / "permissions.xml"), (d / "governance.p7s", ks / "enclaves/governance.xml")]
    return docs


def test_p7s_verify_and_hold_the_xml(ks: Path):
    ca = ks / "public/permissions_ca.cert.pem"
    for p7s, xml in signed_docs(ks):
        assert smime_content(p7s, ca) == xml.read_text(), p7s


def test_p7s_are_signed_as_rustdds_requires(ks: Path):
    for p7s, _ in signed_docs(ks):
        head = p7s.read_text().split("\n\n", 1)[0]
        assert 'multipart/signed; protocol="application/x-pkcs7-signature"; micalg="sha-256"' in head
        der = openssl("smime", "-pk7out", "-in", p7s).stdout
        objs = re.findall(r"OBJECT\s+:(\S.*)$", openssl("asn1parse", input=der).stdout, re.M)
        assert "pkcs7-signedData" in objs and "messageDigest" in objs  # signed attributes
        assert objs.count("sha256") >= 2  # the digest algorithm, listed and in the SignerInfo
        assert objs[-1] == "ecdsa-with-SHA256"  # the SignerInfo's signature algorithm
        certs = openssl("pkcs7", "-print_certs", "-noout", input=der).stdout
        assert "subject=CN = sros2CA" in certs  # the signer certificate is included (spec 9.4.1.2)


def test_a_tampered_p7s_does_not_verify(ks: Path, tmp_path: Path):
    p7s = enclave_dir(ks, PLANT) / "permissions.p7s"
    text = p7s.read_text()
    assert "<topic>rt/seat/state</topic>" in text
    bad = tmp_path / "tampered.p7s"
    bad.write_text(text.replace("<topic>rt/seat/state</topic>", "<topic>rt/seat/yield_force_command</topic>", 1))
    out = openssl("smime", "-verify", "-text", "-CAfile", ks / "public/permissions_ca.cert.pem", "-in", bad, check=False)
    assert out.returncode != 0


def test_p7s_do_not_verify_against_another_ca(ks: Path, tmp_path: Path):
    other = tmp_path / "other"
    make(other)
    out = openssl("smime", "-verify", "-text", "-CAfile", other / "public/permissions_ca.cert.pem",
                  "-in", ks / "enclaves/governance.p7s", check=False)
    assert out.returncode != 0


# ---- permissions ---------------------------------------------------------------------------


def grant_of(ks: Path, enclave: str) -> ET.Element:
    root = ET.parse(enclave_dir(ks, enclave) / "permissions.xml").getroot()
    grants = root.findall("permissions/grant")
    assert len(grants) == 1
    return grants[0]


def domain_ids(domains: ET.Element) -> set[int]:
    ids = set()
    for el in domains:
        if el.tag == "id":
            ids.add(int(el.text))
        else:  # id_range
            lo, hi = el.findtext("min"), el.findtext("max")
            ids |= set(range(int(lo or 0), int(hi if hi is not None else 232) + 1))
    return ids


def verdict(grant: ET.Element, action: str, topic: str, domain: int = DOMAIN) -> str:
    """DDS Security 9.4.1.3.2.3: the first rule that applies (domain and a topic pattern, fnmatch
    without FNM_PATHNAME, so * crosses /) decides; none applies: the default."""
    for rule in grant:
        if rule.tag not in ("allow_rule", "deny_rule") or domain not in domain_ids(rule.find("domains")):
            continue
        for crit in rule.findall(action):
            if any(fnmatch.fnmatchcase(topic, t.text) for t in crit.findall("topics/topic")):
                return "ALLOW" if rule.tag == "allow_rule" else "DENY"
    return grant.findtext("default")


@pytest.mark.parametrize("enclave", ENCLAVES)
def test_grant_subject_and_validity_are_the_certificates(ks: Path, enclave: str):
    g = grant_of(ks, enclave)
    cert = enclave_dir(ks, enclave) / "cert.pem"
    assert g.get("name") == enclave
    assert g.findtext("subject_name") == subject(cert) == f"CN={enclave}"
    nb, na = cert_dates(cert)
    # sros2's format (Python isoformat of the certificate's UTC times, no zone: UTC by the spec).
    assert g.findtext("validity/not_before") == nb.strftime("%Y-%m-%dT%H:%M:%S")
    assert g.findtext("validity/not_after") == na.strftime("%Y-%m-%dT%H:%M:%S")
    assert g.findtext("default") == "DENY"


def test_plant_permissions(ks: Path):
    g = grant_of(ks, PLANT)
    allowed_pub = ["rt/seat/state", "rt/seat/body_accelerations", "rt/seat/injury_assessment",
                   "rt/seat/sensors/floor_imu", "rt/seat/sensors/seat_imu", "rt/seat/sensors/stroke",
                   "rt/seat/sensors/impact_velocity", "rt/clock", "rt/rosout", "rt/parameter_events",
                   "rt/diagnostics", "rr/seat_plant_node/get_parametersReply",
                   "rr/seat_plant_node/set_parametersReply", "rr/seat_plant_node/start_runReply",
                   "rr/seat_plant_node/run/_action/send_goalReply", "rt/seat_plant_node/run/_action/feedback",
                   "rt/seat_plant_node/run/_action/status", "ros_discovery_info"]
    allowed_sub = ["rt/seat/yield_force_command", "rt/parameter_events", "ros_discovery_info",
                   "rq/seat_plant_node/get_parametersRequest", "rq/seat_plant_node/describe_parametersRequest",
                   "rq/seat_plant_node/start_runRequest", "rq/seat_plant_node/run/_action/cancel_goalRequest"]
    for t in allowed_pub:
        assert verdict(g, "publish", t) == "ALLOW", t
    for t in allowed_sub:
        assert verdict(g, "subscribe", t) == "ALLOW", t
    denied_pub = ["rt/seat/yield_force_command", "rt/seat/estimated_state", "rq/seat_plant_node/get_parametersRequest",
                  "rr/mr_controller_node/get_parametersReply", "rt/rig2/seat/state", "rt/chatter"]
    denied_sub = ["rt/seat/state", "rt/seat/sensors/floor_imu", "rt/rosout",
                  "rq/mr_controller_node/set_parametersRequest", "rt/rig2/seat/yield_force_command"]
    for t in denied_pub:
        assert verdict(g, "publish", t) == "DENY", t
    for t in denied_sub:
        assert verdict(g, "subscribe", t) == "DENY", t
    # Nothing on another domain.
    assert verdict(g, "publish", "rt/seat/state", domain=DOMAIN + 1) == "DENY"


def test_controller_permissions(ks: Path):
    g = grant_of(ks, CONTROLLER)
    for t in ["rt/seat/yield_force_command", "rt/seat/estimated_state", "rt/rosout", "rt/parameter_events",
              "rt/diagnostics", "rr/mr_controller_node/set_parametersReply", "ros_discovery_info"]:
        assert verdict(g, "publish", t) == "ALLOW", t
    for t in ["rt/seat/state", "rt/seat/sensors/floor_imu", "rt/seat/sensors/impact_velocity", "rt/clock",
              "rt/parameter_events", "rq/mr_controller_node/get_parametersRequest", "ros_discovery_info"]:
        assert verdict(g, "subscribe", t) == "ALLOW", t
    for t in ["rt/seat/state", "rt/clock", "rt/seat/body_accelerations", "rt/seat/sensors/floor_imu",
              "rr/seat_plant_node/start_runReply"]:
        assert verdict(g, "publish", t) == "DENY", t
    for t in ["rt/seat/yield_force_command", "rq/seat_plant_node/start_runRequest", "rt/seat/injury_assessment"]:
        assert verdict(g, "subscribe", t) == "DENY", t


def test_monitor_hears_everything_and_commands_nothing(ks: Path):
    g = grant_of(ks, MONITOR)
    for t in ["rt/seat/state", "rt/seat/yield_force_command", "rt/seat/body_accelerations", "rt/seat/injury_assessment",
              "rt/seat/estimated_state", "rt/seat/sensors/stroke", "rt/diagnostics", "rt/rosout", "rt/clock",
              "ros_discovery_info"]:
        assert verdict(g, "subscribe", t) == "ALLOW", t
    # Its own nodes' parameter services (a recorder's, any name)...
    for t in ["rt/rosout", "rt/parameter_events", "ros_discovery_info", "rr/rosbag2_recorder/get_parametersReply"]:
        assert verdict(g, "publish", t) == "ALLOW", t
    assert verdict(g, "subscribe", "rq/rosbag2_recorder/get_parametersRequest") == "ALLOW"
    # ...but no call to any service, and never the pair's servers, in any namespace.
    for t in ["rt/seat/yield_force_command", "rt/seat/state", "rt/seat/sensors/stroke", "rt/clock",
              "rq/seat_plant_node/set_parametersRequest", "rq/seat_plant_node/start_runRequest",
              "rq/mr_controller_node/set_parametersRequest", "rr/seat_plant_node/get_parametersReply",
              "rr/rig2/mr_controller_node/set_parametersReply", "rt/rig2/seat/yield_force_command"]:
        assert verdict(g, "publish", t) == "DENY", t
    for t in ["rq/seat_plant_node/set_parametersRequest", "rq/rig2/seat_plant_node/start_runRequest",
              "rr/seat_plant_node/get_parametersReply"]:
        assert verdict(g, "subscribe", t) == "DENY", t


def test_namespace_moves_the_relative_names(tmp_path: Path):
    ks = tmp_path / "ks"
    make(ks, "--namespace", "/rig2", "--enclave-prefix", "/", "--domain", "0")
    plant = ET.parse(ks / "enclaves/seat_plant_node/permissions.xml").getroot().find("permissions/grant")
    ctl = ET.parse(ks / "enclaves/mr_controller_node/permissions.xml").getroot().find("permissions/grant")
    assert plant.findtext("subject_name") == "CN=/seat_plant_node"
    assert verdict(plant, "publish", "rt/rig2/seat/state", 0) == "ALLOW"
    assert verdict(plant, "publish", "rt/seat/state", 0) == "DENY"
    assert verdict(plant, "publish", "rt/clock", 0) == "ALLOW"  # absolute names stay
    assert verdict(plant, "subscribe", "rq/rig2/seat_plant_node/start_runRequest", 0) == "ALLOW"
    assert verdict(ctl, "subscribe", "rt/rig2/seat/state", 0) == "ALLOW"
    assert verdict(ctl, "publish", "rt/rig2/seat/yield_force_command", 0) == "ALLOW"
    assert os.readlink(ks / "enclaves/seat_plant_node/identity_ca.cert.pem") == "../../public/identity_ca.cert.pem"
    assert os.readlink(ks / "enclaves/seat_plant_node/governance.p7s") == "../governance.p7s"
    assert openssl("verify", "-CAfile", ks / "public/ca.cert.pem", ks / "enclaves/seat_plant_node/cert.pem").returncode == 0


# ---- governance ----------------------------------------------------------------------------


def test_governance(ks: Path):
    root = ET.parse(ks / "enclaves/governance.xml").getroot()
    rules = root.findall("domain_access_rules/domain_rule")
    assert len(rules) == 1
    r = rules[0]
    assert domain_ids(r.find("domains")) == {DOMAIN}
    assert r.findtext("allow_unauthenticated_participants") == "false"
    assert r.findtext("enable_join_access_control") == "true"
    for kind in ("discovery_protection_kind", "liveliness_protection_kind", "rtps_protection_kind"):
        assert r.findtext(kind) == "ENCRYPT", kind
    topic_rules = r.findall("topic_access_rules/topic_rule")
    assert topic_rules[-1].findtext("topic_expression") == "*"  # sros2's default, last

    def first_rule(topic: str) -> ET.Element:  # 9.4.1.2.7: the first matching topic_rule applies
        return next(t for t in topic_rules if fnmatch.fnmatchcase(topic, t.findtext("topic_expression")))

    for topic in ("rt/seat/state", "rt/seat/yield_force_command", "rt/rig2/seat/state",
                  "rt/lab/rig2/seat/yield_force_command"):
        rule = first_rule(topic)
        assert rule.findtext("topic_expression") != "*", topic  # an explicit rule, not the catch-all
    for topic in ("rt/seat/state", "rt/rig2/seat/yield_force_command", "rt/seat/body_accelerations",
                  "rt/clock", "rq/seat_plant_node/get_parametersRequest", "ros_discovery_info"):
        rule = first_rule(topic)
        for flag in ("enable_discovery_protection", "enable_liveliness_protection",
                     "enable_read_access_control", "enable_write_access_control"):
            assert rule.findtext(flag) == "true", (topic, flag)
        assert rule.findtext("metadata_protection_kind") == "ENCRYPT", topic
        assert rule.findtext("data_protection_kind") == "ENCRYPT", topic


def test_rtps_protection_option(tmp_path: Path):
    ks = tmp_path / "ks"
    make(ks, "--rtps-protection", "SIGN")
    root = ET.parse(ks / "enclaves/governance.xml").getroot()
    assert root.findtext("domain_access_rules/domain_rule/rtps_protection_kind") == "SIGN"
    assert domain_ids(root.find("domain_access_rules/domain_rule/domains")) == {0}


# ---- schema --------------------------------------------------------------------------------

# The DDS Security 1.1 XSDs (omg_shared_ca_governance.xsd / omg_shared_ca_permissions.xsd, as
# sros2 ships them) as child-sequence patterns: each child tag followed by ";".
PROTECTION = {"NONE", "SIGN", "ENCRYPT", "SIGN_WITH_ORIGIN_AUTHENTICATION", "ENCRYPT_WITH_ORIGIN_AUTHENTICATION"}
BASIC_PROTECTION = {"NONE", "SIGN", "ENCRYPT"}
BOOLEAN = {"true", "false", "1", "0"}
DOMAINS = r"((id|id_range);)+"
GOVERNANCE = {
    "dds": r"domain_access_rules;",
    "domain_access_rules": r"(domain_rule;)+",
    "domain_rule": r"domains;allow_unauthenticated_participants;enable_join_access_control;"
                   r"discovery_protection_kind;liveliness_protection_kind;rtps_protection_kind;topic_access_rules;",
    "domains": DOMAINS,
    "id_range": r"(min;(max;)?|max;)",
    "topic_access_rules": r"(topic_rule;)+",
    "topic_rule": r"topic_expression;enable_discovery_protection;enable_liveliness_protection;"
                  r"enable_read_access_control;enable_write_access_control;metadata_protection_kind;data_protection_kind;",
}
PERMISSIONS = {
    "dds": r"permissions;",
    "permissions": r"(grant;)+",
    "grant": r"subject_name;validity;((allow_rule|deny_rule);)+default;",
    "validity": r"not_before;not_after;",
    "allow_rule": r"domains;(publish;)*(subscribe;)*(relay;)*",
    "deny_rule": r"domains;(publish;)*(subscribe;)*(relay;)*",
    "domains": DOMAINS,
    "id_range": r"(min;(max;)?|max;)",
    "topics": r"(topic;)+",
    "partitions": r"(partition;)+",
}
LEAVES = {
    "allow_unauthenticated_participants": BOOLEAN, "enable_join_access_control": BOOLEAN,
    "enable_discovery_protection": BOOLEAN, "enable_liveliness_protection": BOOLEAN,
    "enable_read_access_control": BOOLEAN, "enable_write_access_control": BOOLEAN,
    "discovery_protection_kind": PROTECTION, "liveliness_protection_kind": PROTECTION,
    "rtps_protection_kind": PROTECTION, "metadata_protection_kind": PROTECTION,
    "data_protection_kind": BASIC_PROTECTION, "default": {"ALLOW", "DENY"},
}
XSD_DATETIME = re.compile(r"-?\d{4,}-\d\d-\d\dT\d\d:\d\d:\d\d(\.\d+)?(Z|[+-]\d\d:\d\d)?")


def check_structure(el: ET.Element, schema: dict[str, str], path: str = "") -> None:
    here = f"{path}/{el.tag}"
    kids = list(el)
    if el.tag in ("publish", "subscribe", "relay"):  # xs:all: topics once, partitions/data_tags optional
        tags = sorted(k.tag for k in kids)
        assert tags.count("topics") == 1 and set(tags) <= {"topics", "partitions", "data_tags"}, here
        assert len(tags) == len(set(tags)), here
    elif el.tag in schema:
        seq = "".join(f"{k.tag};" for k in kids)
        assert re.fullmatch(schema[el.tag], seq), f"{here}: children {seq!r} do not match {schema[el.tag]!r}"
        assert not (el.text or "").strip(), f"{here}: text in a complex element"
    else:
        assert not kids, f"{here}: unexpected children"
        text = (el.text or "").strip()
        if el.tag in LEAVES:
            assert text in LEAVES[el.tag], f"{here}: {text!r}"
        elif el.tag in ("id", "min", "max"):
            assert text.isdigit(), f"{here}: {text!r}"
        elif el.tag in ("not_before", "not_after"):
            assert XSD_DATETIME.fullmatch(text), f"{here}: {text!r} is not an xs:dateTime"
        elif el.tag in ("topic_expression", "topic", "subject_name"):
            assert text, f"{here}: empty"
        elif el.tag not in ("partition",):
            raise AssertionError(f"{here}: element not in the schema")
    if el.tag == "grant":
        assert el.get("name"), f"{here}: the name attribute is required"
    for k in kids:
        check_structure(k, schema, here)


def xml_files(ks: Path) -> list[tuple[Path, str]]:
    return [(ks / "enclaves/governance.xml", "governance")] + [
        (enclave_dir(ks, e) / "permissions.xml", "permissions") for e in ENCLAVES]


def test_xml_structure_follows_the_dds_security_schema(ks: Path):
    for xml, kind in xml_files(ks):
        root = ET.parse(xml).getroot()  # well-formed
        assert root.tag == "dds"
        check_structure(root, GOVERNANCE if kind == "governance" else PERMISSIONS)


def xsd_dir() -> Path | None:
    candidates = [os.environ.get("DDS_SECURITY_XSD_DIR", "")]
    candidates += glob.glob("/opt/ros/*/lib/python3*/site-packages/sros2/policy/schemas/dds")
    candidates += glob.glob("/usr/lib/python3/dist-packages/sros2/policy/schemas/dds")
    for c in candidates:
        if c and (Path(c) / "governance.xsd").is_file() and (Path(c) / "permissions.xsd").is_file():
            return Path(c)
    return None


def test_xml_validates_against_the_xsds(ks: Path):
    d = xsd_dir()
    if d is None:
        pytest.skip("no DDS Security XSDs here (set DDS_SECURITY_XSD_DIR to a directory with governance.xsd "
                    "and permissions.xsd, e.g. sros2/policy/schemas/dds); the structural check above ran")
    xmllint = shutil.which("xmllint")
    try:
        from lxml import etree  # type: ignore
    except ImportError:
        etree = None
    if xmllint is None and etree is None:
        pytest.skip("no XSD validator (apt install libxml2-utils, or lxml)")
    for xml, kind in xml_files(ks):
        xsd = d / f"{kind}.xsd"
        if xmllint:
            out = run(xmllint, "--noout", "--schema", xsd, xml, check=False)
            assert out.returncode == 0, out.stderr
        else:
            schema = etree.XMLSchema(etree.parse(str(xsd)))
            assert schema.validate(etree.parse(str(xml))), schema.error_log


# ---- the script's guards -------------------------------------------------------------------


def test_refuses_an_existing_keystore_and_force_replaces_it(tmp_path: Path):
    ks = tmp_path / "ks"
    make(ks)
    before = (ks / "public/ca.cert.pem").read_text()
    again = make(ks, check=False)
    assert again.returncode != 0 and "--force" in again.stderr
    assert (ks / "public/ca.cert.pem").read_text() == before  # untouched
    make(ks, "--force")
    assert (ks / "public/ca.cert.pem").read_text() != before  # a new CA
    assert openssl("verify", "-CAfile", ks / "public/ca.cert.pem", enclave_dir(ks, PLANT) / "cert.pem").returncode == 0
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".ks.")]  # no leftovers


def test_force_never_replaces_something_else(tmp_path: Path):
    d = tmp_path / "notes"
    d.mkdir()
    (d / "keep.txt").write_text("mine")
    out = make(d, "--force", check=False)
    assert out.returncode != 0 and "not touching it" in out.stderr
    assert (d / "keep.txt").read_text() == "mine"
    f = tmp_path / "file"
    f.write_text("x")
    assert make(f, check=False).returncode != 0


def test_an_empty_directory_is_used(tmp_path: Path):
    d = tmp_path / "empty"
    d.mkdir()
    make(d)
    assert (d / "enclaves/governance.p7s").is_file()


@pytest.mark.parametrize("opts", [
    ["--domain", "233"], ["--domain", "x"], ["--enclave-prefix", "seat_testbed"],
    ["--enclave-prefix", "/seat testbed"], ["--enclave-prefix", "/a//b"], ["--enclave-prefix", "/1abc"],
    ["--namespace", "/rig2/"], ["--rtps-protection", "MAYBE"], ["--days", "0"], ["--bogus"],
])
def test_bad_arguments_fail(tmp_path: Path, opts: list[str]):
    out = make(tmp_path / "ks", *opts, check=False)
    assert out.returncode != 0
    assert not (tmp_path / "ks").exists()


def test_domain_defaults_to_ros_domain_id(tmp_path: Path):
    env = dict(os.environ, ROS_DOMAIN_ID="42")
    run("bash", SCRIPT, tmp_path / "ks", env=env)
    root = ET.parse(tmp_path / "ks/enclaves/governance.xml").getroot()
    assert root.findtext("domain_access_rules/domain_rule/domains/id") == "42"
