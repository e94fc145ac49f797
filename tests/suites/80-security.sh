#!/usr/bin/env bash
# 80-security: only the controller may command the damper, with DDS Security the SROS2 way.
#   - test_keystore.py: launch-scripts/make-keystore.sh (openssl only) makes the layout
#     `ros2 security create_keystore` / `create_enclave` make, certificates that verify against
#     the identity CA, governance and permissions signed by the permissions CA (S/MIME, SHA-256),
#     each enclave's grant (plant, controller, a read-only monitor), ENCRYPT for the control loop;
#   - test_secure_pair.py: the pair under ROS_SECURITY_ENABLE=true / Enforce with its enclaves
#     runs the crash exactly as unsecured; a rogue without credentials, one with the monitor's
#     identity, and one with forged permissions never command the damper; rcl's Enforce and
#     Permissive rules; the launch file's enclave_prefix and run-pair.sh --keystore;
#   - test_secure_interop.py: the secured RustDDS plant against eProsima Fast DDS 2.9 with the
#     same keystore (tests/security/fastdds, built here with g++).
# The harness runs it inside a private network namespace; it refuses to start DDS anywhere else.
set -u
. "$(dirname "$0")/lib.bash"
require_loopback_only
bash tests/security/fastdds/build.sh || echo "80-security: the Fast DDS secure peer did not build: its test fails" >&2
run_pytest -q -rfEsxX tests/security
