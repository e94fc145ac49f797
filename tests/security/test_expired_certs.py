"""A keystore whose certificate is out of its validity (issue 21, part 5): the plant's enclave
cert.pem expired, cert.pem not yet valid, the identity CA expired. Under Enforce the node stops
at start-up, before its participant exists, with an error naming the file, its notBefore and
notAfter and the current time. Under Permissive too: Permissive relaxes only *missing* files
(rcl's rule); a present certificate that is out of date is a broken keystore, never silently
used nor silently dropped for an unsecured run (crates/ros_node_kit/src/security.rs).

The certificates are re-issued with `openssl ca -startdate/-enddate` by the keystore's own CA
key (same subject, same key: only the dates differ), so nothing but the validity is wrong.
"""
import re
import subprocess

import pytest

from testlib import REPO, base_env, p

pytestmark = pytest.mark.usefixtures("node_binaries")
SCRIPT = REPO / "launch-scripts" / "make-keystore.sh"
PLANT = "/seat_testbed/seat_plant_node"
REFUSE_WITHIN_S = 8

CA_CNF = """[ ca ]
default_ca = x
[ x ]
dir = {d}
database = $dir/index.txt
new_certs_dir = $dir
serial = $dir/serial
default_md = sha256
policy = p
unique_subject = no
copy_extensions = none
preserve = yes
[ p ]
commonName = supplied
[ req ]
distinguished_name = dn
prompt = no
string_mask = utf8only
utf8 = yes
[ dn ]
CN = unused
[ ca_ext ]
basicConstraints = critical, CA:TRUE, pathlen:1
subjectKeyIdentifier = none
authorityKeyIdentifier = none
[ identity_ext ]
basicConstraints = CA:FALSE
subjectKeyIdentifier = none
authorityKeyIdentifier = none
"""


@pytest.fixture
def keystore(domain, tmp_path):
    ks = tmp_path / "keystore"
    subprocess.run(["bash", SCRIPT, ks, "--domain", str(domain)], check=True, capture_output=True)
    return ks


def reissue(tmp_path, out, key, subject, start, end, ext, ca_cert=None, ca_key=None):
    """Re-signs `key`'s certificate `out` valid from `start` to `end` (YYMMDDHHMMSSZ)."""
    d = tmp_path / "ca"
    d.mkdir(exist_ok=True)
    (d / "index.txt").write_text("")
    (d / "serial").write_text("01\n")
    cnf = d / "ca.cnf"
    cnf.write_text(CA_CNF.format(d=d))
    csr = d / "req.csr"
    subprocess.run(["openssl", "req", "-new", "-config", cnf, "-key", key, "-subj", subject, "-utf8", "-out", csr],
                   check=True, capture_output=True)
    signer = ["-selfsign", "-keyfile", key] if ca_cert is None else ["-cert", ca_cert, "-keyfile", ca_key]
    if out.is_symlink():
        out.unlink()
    subprocess.run(["openssl", "ca", "-batch", "-config", cnf, *signer, "-in", csr, "-out", out, "-notext",
                    "-rand_serial", "-md", "sha256", "-startdate", start, "-enddate", end, "-extensions", ext,
                    "-preserveDN"], check=True, capture_output=True)


def refused(launch, env, strategy):
    plant = launch("plant", "--enclave", PLANT, *p(exit_after_run=True), env=env)
    rc = plant.wait(REFUSE_WITHIN_S + 2)
    assert rc not in (0, None) and rc > 0, f"{strategy}: exit code {rc}\n{plant.stderr_tail()}"
    assert plant.elapsed() < REFUSE_WITHIN_S and not plant.events("start"), plant.stderr_tail()
    lines = [x for x in plant.stderr().splitlines() if x.startswith("seat_plant_node: error:")]
    assert len(lines) == 1, plant.stderr_tail()
    print(f"\n{strategy}, {plant.elapsed() * 1e3:.0f} ms: {lines[0]}")
    return lines[0]


CASES = {
    # file in the enclave, subject, validity, extensions, signed by the CA (else self-signed)
    "cert-expired": ("cert.pem", "/CN=\\/seat_testbed\\/seat_plant_node", "200101000000Z", "210101000000Z",
                     "identity_ext", True, "expired", "notBefore 2020-01-01T00:00:00Z, notAfter 2021-01-01T00:00:00Z"),
    "cert-not-yet-valid": ("cert.pem", "/CN=\\/seat_testbed\\/seat_plant_node", "400101000000Z", "410101000000Z",
                           "identity_ext", True, "not yet valid",
                           "notBefore 2040-01-01T00:00:00Z, notAfter 2041-01-01T00:00:00Z"),
    "identity-ca-expired": ("identity_ca.cert.pem", "/CN=sros2CA", "200101000000Z", "210101000000Z", "ca_ext", False,
                            "expired", "notBefore 2020-01-01T00:00:00Z, notAfter 2021-01-01T00:00:00Z"),
}


@pytest.mark.parametrize("case", CASES)
def test_a_certificate_out_of_its_validity_stops_the_node(launch, domain, keystore, tmp_path, case):
    name, subject, start, end, ext, by_ca, state, dates = CASES[case]
    enclave = keystore / "enclaves" / PLANT.lstrip("/")
    key = enclave / "key.pem" if by_ca else keystore / "private" / "ca.key.pem"
    ca = ["public/identity_ca.cert.pem", "private/identity_ca.key.pem"] if by_ca else []
    reissue(tmp_path, enclave / name, key, subject, start, end, ext, *[keystore / c for c in ca])
    for strategy in ("Enforce", "Permissive"):
        env = base_env(domain, ROS_SECURITY_ENABLE="true", ROS_SECURITY_STRATEGY=strategy, ROS_SECURITY_KEYSTORE=keystore)
        line = refused(launch, env, strategy)
        assert f"'{enclave / name}'" in line and f"certificate is {state}" in line and dates in line, line
        assert re.search(r"now \d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", line), line
        assert f"ROS_SECURITY_STRATEGY={strategy}" in line, line
        if strategy == "Permissive":
            assert "Permissive relaxes only missing files" in line, line
