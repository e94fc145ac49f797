#!/usr/bin/env bash
# make-keystore.sh: an SROS2 keystore for the seat testbed, made with openssl alone.
#
#   launch-scripts/make-keystore.sh KEYSTORE_DIR [--domain N] [--enclave-prefix /seat_testbed]
#                                   [--namespace /NS] [--rtps-protection ENCRYPT|SIGN|NONE]
#                                   [--days 3650] [--force]
#
# Lays out what `ros2 security create_keystore KEYSTORE_DIR` followed by
# `ros2 security create_enclave KEYSTORE_DIR /seat_testbed/seat_plant_node` (and the same for
# mr_controller_node) lay out (sros2 0.13, Jazzy), without a ROS installation:
#
#   public/ca.cert.pem                   self-signed CA, prime256v1 ECDSA, CN=sros2CA,
#                                        basicConstraints critical CA:TRUE,pathlen:1, SHA-256
#   public/{identity,permissions}_ca.cert.pem -> ca.cert.pem   (one CA for both roles)
#   private/ca.key.pem                   PKCS#8 PEM, unencrypted (as sros2), mode 0600
#   private/{identity,permissions}_ca.key.pem -> ca.key.pem
#   enclaves/governance.xml, governance.p7s (S/MIME, signed by the permissions CA)
#   enclaves/<prefix>/<node>/key.pem, cert.pem          identity: CN=<enclave name>, signed by
#                                                       the identity CA, basicConstraints CA:FALSE
#   enclaves/<prefix>/<node>/permissions.xml, permissions.p7s
#   enclaves/<prefix>/<node>/{governance.p7s, identity_ca.cert.pem, permissions_ca.cert.pem}
#                                        relative symlinks to the keystore's files
#
# Differences from sros2, on purpose:
#   - governance: rtps_protection_kind ENCRYPT (sros2's default is SIGN; --rtps-protection
#     SIGN gives sros2's), and explicit ENCRYPT rules for seat/state and seat/yield_force_command
#     (any namespace) ahead of sros2's catch-all "*" rule, so loosening the catch-all later
#     cannot loosen the control loop.
#   - permissions: a least-privilege grant per node (the topics and services it really uses)
#     instead of sros2's allow-everything default policy; default DENY as in sros2.
#   - a third enclave, <prefix>/monitor, for a lab's recorder or viewer (rosbag2 record,
#     ros2 topic echo): it may subscribe to every seat topic and publish none of them, so it can
#     never command the damper.
#   - private keys are 0600 (sros2 leaves them to the umask).
#
# Use it (the nodes read ROS 2's security variables as rcl does; see docs/SECURITY-NOTES.md):
#   export ROS_SECURITY_KEYSTORE=KEYSTORE_DIR ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce
#   seat_plant_node --ros-args --enclave /seat_testbed/seat_plant_node
#
# Refuses an existing non-empty KEYSTORE_DIR; --force replaces one that is a keystore (has
# enclaves/governance.p7s), never any other directory. The new keystore is built beside the
# target and moved into place only when complete.

set -euo pipefail

prog=$(basename "$0")
usage() {
    sed -n '4,7p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit 2
}
die() { echo "$prog: $*" >&2; exit 1; }

keystore=""
domain="${ROS_DOMAIN_ID:-0}"
[[ -n "$domain" ]] || domain=0
prefix="/seat_testbed"
namespace="/"
rtps_protection="ENCRYPT"
days=3650
force=false

while (($#)); do
    case "$1" in
        --domain) domain="${2:?--domain needs N}"; shift 2 ;;
        --domain=*) domain="${1#*=}"; shift ;;
        --enclave-prefix) prefix="${2:?--enclave-prefix needs a path}"; shift 2 ;;
        --enclave-prefix=*) prefix="${1#*=}"; shift ;;
        --namespace) namespace="${2:?--namespace needs a namespace}"; shift 2 ;;
        --namespace=*) namespace="${1#*=}"; shift ;;
        --rtps-protection) rtps_protection="${2:?--rtps-protection needs a kind}"; shift 2 ;;
        --rtps-protection=*) rtps_protection="${1#*=}"; shift ;;
        --days) days="${2:?--days needs N}"; shift 2 ;;
        --days=*) days="${1#*=}"; shift ;;
        --force) force=true; shift ;;
        -h|--help) usage ;;
        -*) echo "$prog: unknown option $1" >&2; usage ;;
        *) [[ -z "$keystore" ]] || { echo "$prog: one KEYSTORE_DIR only" >&2; usage; }; keystore="$1"; shift ;;
    esac
done
[[ -n "$keystore" ]] || usage

# ---- arguments -----------------------------------------------------------------------------
[[ "$domain" =~ ^[0-9]+$ ]] && ((10#$domain <= 232)) || die "--domain: $domain is not a DDS domain id (0-232)"
domain=$((10#$domain))
[[ "$days" =~ ^[0-9]+$ ]] && ((10#$days >= 1 && 10#$days <= 9000)) || die "--days: $days is not 1-9000"
case "$rtps_protection" in NONE|SIGN|ENCRYPT) ;; *) die "--rtps-protection: $rtps_protection is not NONE, SIGN or ENCRYPT" ;; esac
# rcl's namespace rules (sros2 validates enclave names with them): absolute, tokens of
# [A-Za-z0-9_] not starting with a digit, no empty token, no trailing slash (but "/").
valid_ns() { [[ "$1" == "/" || "$1" =~ ^(/[A-Za-z_][A-Za-z0-9_]*)+$ ]]; }
valid_ns "$prefix" || die "--enclave-prefix: '$prefix' is not a valid absolute namespace"
valid_ns "$namespace" || die "--namespace: '$namespace' is not a valid absolute namespace"
command -v openssl >/dev/null || die "openssl not found"

ns="${namespace%/}"        # "" for the root namespace, else "/rig2"
pfx="${prefix%/}"          # "" for "/", else "/seat_testbed"

# ---- refuse to clobber ---------------------------------------------------------------------
keystore="${keystore%/}"
[[ -n "$keystore" ]] || die "refusing to use / as a keystore"
if [[ -e "$keystore" || -L "$keystore" ]]; then
    [[ -d "$keystore" && ! -L "$keystore" ]] || die "$keystore exists and is not a directory"
    if [[ -n "$(ls -A "$keystore")" ]]; then
        if ! $force; then
            die "$keystore exists and is not empty (an existing keystore is replaced only with --force)"
        fi
        [[ -f "$keystore/enclaves/governance.p7s" ]] ||
            die "--force replaces a keystore only: $keystore has no enclaves/governance.p7s, not touching it"
    fi
fi
parent=$(dirname "$keystore")
mkdir -p "$parent"
parent=$(cd "$parent" && pwd -P)
name=$(basename "$keystore")
case "$name" in .|..) die "give the keystore directory by name, not as '$name'" ;; esac
final="$parent/$name"

umask 022
build=$(mktemp -d "$parent/.$name.new.XXXXXX")
work=$(mktemp -d)
cleanup() { rm -rf "$work"; [[ -z "${build:-}" ]] || rm -rf "$build"; }
trap cleanup EXIT

# ---- openssl helpers -----------------------------------------------------------------------
# `openssl ca` rather than `req -x509` / `x509 -req`: it alone (in OpenSSL 3.0) sets notBefore,
# which sros2 puts a day in the past (clock skew between machines; Connext refuses a
# "future" certificate), and it adds only the extensions named in ca_ext / identity_ext.
mkdir -p "$work/ca/newcerts"
: > "$work/ca/index.txt"
openssl rand -hex 16 > "$work/ca/serial"   # unused: -rand_serial, but `openssl ca` wants the file
cat > "$work/ca.cnf" <<EOF
[ ca ]
default_ca = keystore_ca
[ keystore_ca ]
dir = $work/ca
database = \$dir/index.txt
new_certs_dir = \$dir/newcerts
serial = \$dir/serial
default_md = sha256
policy = policy_cn
unique_subject = no
email_in_dn = no
copy_extensions = none
preserve = yes
[ policy_cn ]
commonName = supplied
[ req ]
distinguished_name = req_dn
prompt = no
string_mask = utf8only
utf8 = yes
[ req_dn ]
CN = unused
# Only the extension sros2 sets, basicConstraints (openssl ca would add key identifiers).
[ ca_ext ]
basicConstraints = critical, CA:TRUE, pathlen:1
subjectKeyIdentifier = none
authorityKeyIdentifier = none
[ identity_ext ]
basicConstraints = CA:FALSE
subjectKeyIdentifier = none
authorityKeyIdentifier = none
EOF

start=$(date -u -d '1 day ago' +%y%m%d%H%M%SZ)
end=$(date -u -d "$days days" +%y%m%d%H%M%SZ)

new_key() { # PATH: a prime256v1 key, PKCS#8 PEM, unencrypted (sros2's format)
    (umask 077 && openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 \
        -pkeyopt ec_param_enc:named_curve -out "$1" 2>/dev/null)
}
sign_cert() { # KEY SUBJECT EXTENSIONS OUT [CA_CERT CA_KEY]: no CA means self-signed
    local csr="$work/req.csr"
    openssl req -new -config "$work/ca.cnf" -key "$1" -subj "$2" -utf8 -out "$csr"
    local -a signer=(-selfsign -keyfile "$1")
    [[ $# -lt 6 ]] || signer=(-cert "$5" -keyfile "$6")
    openssl ca -batch -config "$work/ca.cnf" "${signer[@]}" -in "$csr" -out "$4" -notext \
        -rand_serial -md sha256 -startdate "$start" -enddate "$end" -extensions "$3" \
        -preserveDN 2>"$work/ca.log" || { cat "$work/ca.log" >&2; die "openssl ca failed for $2"; }
}
smime_sign() { # IN OUT: S/MIME, clear-signed (detached), text/plain, signer certificate included
    openssl smime -sign -text -md sha256 -in "$1" -out "$2" \
        -signer "$build/public/permissions_ca.cert.pem" -inkey "$build/private/permissions_ca.key.pem"
}
iso_date() { # notBefore=/notAfter= line of `openssl x509` -> 2026-01-01T00:00:00 (UTC, as sros2)
    date -u -d "${1#*=}" +%Y-%m-%dT%H:%M:%S
}
rel_link() { # TARGET LINK: a relative symlink, as sros2 makes them
    ln -s "$(realpath -m -s --relative-to="$(dirname "$2")" "$1")" "$2"
}

# ---- create_keystore -----------------------------------------------------------------------
chmod 755 "$build"
mkdir -p "$build/public" "$build/private" "$build/enclaves"
chmod 700 "$build/private"
new_key "$build/private/ca.key.pem"
sign_cert "$build/private/ca.key.pem" "/CN=sros2CA" ca_ext "$build/public/ca.cert.pem"
for role in identity_ca permissions_ca; do
    ln -s ca.cert.pem "$build/public/$role.cert.pem"
    ln -s ca.key.pem "$build/private/$role.key.pem"
done

topic_rule() { # EXPRESSION: the protections the brief asks for (and sros2's "*" rule has)
    cat <<EOF
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
EOF
}
{
    cat <<EOF
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id>$domain</id>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>$rtps_protection</rtps_protection_kind>
      <topic_access_rules>
EOF
    # The control loop, in the root namespace and in any other (DDS names; first match wins).
    for t in seat/state seat/yield_force_command; do
        topic_rule "rt/$t"
        topic_rule "rt/*/$t"
    done
    # sros2's default rule for everything else.
    topic_rule "*"
    cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
} > "$build/enclaves/governance.xml"
smime_sign "$build/enclaves/governance.xml" "$build/enclaves/governance.p7s"

# ---- create_enclave, with a least-privilege policy per node --------------------------------
# DDS topic names (rmw's mangling): rt<topic>, services rq<service>Request / rr<service>Reply.
# Relative topics (seat/*) and node-private services move with --namespace; /clock, /rosout,
# /parameter_events and /diagnostics are absolute. The run action's services are the plant's
# services (rq/rr .../run/_action/send_goal...); its feedback and status are the plant's topics.
# Patterns are fnmatch (DDS Security 9.4.1.3).
node_topics() { # NODE DIRECTION -> DDS topic names, one a line
    case "$1:$2" in
        seat_plant_node:publish) printf '%s\n' \
            "rt$ns/seat/state" "rt$ns/seat/body_accelerations" "rt$ns/seat/injury_assessment" \
            "rt$ns/seat/sensors/*" rt/clock rt/rosout rt/parameter_events rt/diagnostics \
            "rr$ns/seat_plant_node/*Reply" "rt$ns/seat_plant_node/run/_action/*" ;;
        seat_plant_node:subscribe) printf '%s\n' \
            "rt$ns/seat/yield_force_command" rt/parameter_events "rq$ns/seat_plant_node/*Request" ;;
        mr_controller_node:publish) printf '%s\n' \
            "rt$ns/seat/yield_force_command" "rt$ns/seat/estimated_state" rt/rosout \
            rt/parameter_events rt/diagnostics "rr$ns/mr_controller_node/*Reply" ;;
        mr_controller_node:subscribe) printf '%s\n' \
            "rt$ns/seat/state" "rt$ns/seat/sensors/*" rt/clock rt/parameter_events \
            "rq$ns/mr_controller_node/*Request" ;;
        # A lab's recorder or viewer (rosbag2, ros2 topic echo, plots): hears every topic of
        # the pair, publishes only what every ROS 2 node publishes about itself, and may serve
        # its own nodes' parameter services (any node name: the deny rule below keeps it from
        # posing as the pair's servers; it may call no service).
        monitor:publish) printf '%s\n' rt/rosout rt/parameter_events "rr/*Reply" ;;
        monitor:subscribe) printf '%s\n' \
            "rt$ns/seat/*" rt/clock rt/rosout rt/parameter_events rt/diagnostics "rq/*Request" \
            "rt$ns/seat_plant_node/run/_action/*" ;;
        monitor-deny:publish) printf '%s\n' "rr*/seat_plant_node/*" "rr*/mr_controller_node/*" ;;
        monitor-deny:subscribe) printf '%s\n' "rq*/seat_plant_node/*" "rq*/mr_controller_node/*" ;;
    esac | LC_ALL=C sort -u    # sorted and de-duplicated, as sros2's permissions.xsl does
}
topics_xml() { # NODE DIRECTION
    echo "        <$2>"
    echo "          <topics>"
    node_topics "$1" "$2" | sed 's|.*|            <topic>&</topic>|'
    echo "          </topics>"
    echo "        </$2>"
}

made_enclaves=()
for node in seat_plant_node mr_controller_node monitor; do
    enclave="$pfx/$node"
    dir="$build/enclaves${enclave}"
    mkdir -p "$dir"
    rel_link "$build/public/identity_ca.cert.pem" "$dir/identity_ca.cert.pem"
    rel_link "$build/public/permissions_ca.cert.pem" "$dir/permissions_ca.cert.pem"
    rel_link "$build/enclaves/governance.p7s" "$dir/governance.p7s"
    new_key "$dir/key.pem"
    sign_cert "$dir/key.pem" "/CN=${enclave//\//\\/}" identity_ext "$dir/cert.pem" \
        "$build/public/identity_ca.cert.pem" "$build/private/identity_ca.key.pem"
    not_before=$(iso_date "$(openssl x509 -in "$dir/cert.pem" -noout -startdate)")
    not_after=$(iso_date "$(openssl x509 -in "$dir/cert.pem" -noout -enddate)")
    {
        cat <<EOF
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$enclave">
      <subject_name>CN=$enclave</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
EOF
        if [[ "$node" == monitor ]]; then
            # The first rule that matches decides (DDS Security 9.4.1.3.2.3).
            printf '      <deny_rule>\n        <domains>\n          <id>%s</id>\n        </domains>\n' "$domain"
            topics_xml monitor-deny publish
            topics_xml monitor-deny subscribe
            echo "      </deny_rule>"
        fi
        cat <<EOF
      <allow_rule>
        <domains>
          <id>$domain</id>
        </domains>
EOF
        topics_xml "$node" publish
        topics_xml "$node" subscribe
        # ros2-client's Context publishes and reads the ROS graph topic (no rt/ prefix), as
        # rmw_fastrtps/rmw_cyclonedds do; sros2 adds this rule for those RMWs.
        cat <<EOF
      </allow_rule>
      <allow_rule>
        <domains>
          <id>$domain</id>
        </domains>
        <publish>
          <topics>
            <topic>ros_discovery_info</topic>
          </topics>
        </publish>
        <subscribe>
          <topics>
            <topic>ros_discovery_info</topic>
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
    } > "$dir/permissions.xml"
    smime_sign "$dir/permissions.xml" "$dir/permissions.p7s"
    made_enclaves+=("$enclave")
done

# Every identity verifies against its CA, every signed document against the permissions CA.
for e in "${made_enclaves[@]}"; do
    openssl verify -CAfile "$build/public/identity_ca.cert.pem" "$build/enclaves$e/cert.pem" >/dev/null ||
        die "self-check: $e/cert.pem does not verify"
done
while IFS= read -r p7s; do
    openssl smime -verify -CAfile "$build/public/permissions_ca.cert.pem" -in "$p7s" -text \
        -out /dev/null 2>/dev/null || die "self-check: ${p7s#"$build"/} does not verify"
done < <(find "$build/enclaves" -name '*.p7s' -type f)

# ---- into place ----------------------------------------------------------------------------
old=""
if [[ -d "$final" ]]; then
    old=$(mktemp -d "$parent/.$name.old.XXXXXX")
    rmdir "$old"
    mv "$final" "$old"
fi
mv "$build" "$final"
build=""
[[ -z "$old" ]] || rm -rf "$old"

echo "$prog: made SROS2 keystore $final (domain $domain, rtps_protection_kind $rtps_protection, namespace $namespace)"
(cd "$final" && find . -mindepth 1 \( -type f -o -type l \) | LC_ALL=C sort | while IFS= read -r f; do
    if [[ -L "$f" ]]; then echo "  ${f#./} -> $(readlink "$f")"; else echo "  ${f#./}"; fi
done)
echo "enclaves:"
for e in "${made_enclaves[@]}"; do
    echo "  $e  ($(openssl x509 -in "$final/enclaves$e/cert.pem" -noout -subject -nameopt RFC2253), $(openssl x509 -in "$final/enclaves$e/cert.pem" -noout -enddate))"
done
echo "use: ROS_SECURITY_KEYSTORE=$final ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce <node> --ros-args --enclave ${made_enclaves[0]}"
