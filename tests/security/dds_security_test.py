#!/usr/bin/env python3
"""The keystore of deploy/security/make_keystore.sh, used by real DDS.

    tests/security/dds_security_test.py [SOURCE_DIR [DOMAIN]]

Python 3 standard library only; no compiled project code:

* Cyclone DDS (Debian's libddsc.so.0debian and its security plugins, through
  ctypes): every enclave joins with authentication, access control and
  encryption; for every topic of any grant (and one outside them) a writer
  and a reader can be created exactly when the enclave's permissions.xml
  grants publish / subscribe; samples flow from the planner to the simulator
  on rt/cmd_vel, but not from a participant of another keystore, nor from or
  to a participant without security.
* Fast DDS 2.9 (Debian's fast-discovery-server, a Fast DDS participant made
  from an XML profile with the dds.sec.* properties): every enclave is
  accepted; an enclave whose permissions are another role's is refused.

Exit 0: passed; 1: a check failed; 77: neither Cyclone DDS nor Fast DDS
(with their security plugins) is installed, nothing was checked. DOMAIN
(default 161) is the DDS domain of the checks; it uses UDP on 127.0.0.1.
"""
import ctypes
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

CYCLONE_LIB = "libddsc.so.0debian"
CYCLONE_PLUGIN_DIR = "/usr/lib/x86_64-linux-gnu/libddsc0debian"
FAST_DISCOVERY_SERVER = "fast-discovery-server"
OUTSIDER_TOPIC = "rt/not_granted_to_anyone"


# ---- the Cyclone DDS side (also run as a child process: one configuration per process) ----
def cyclone_config(enclave):
    """A Cyclone DDS configuration on 127.0.0.1; with <Security> for `enclave` unless None."""
    security = ""
    if enclave is not None:
        # The plugins by their upstream names: Debian's libddsc looks them up in
        # CYCLONE_PLUGIN_DIR (upstream: the loader path). URIs as for Fast DDS.
        e = "file://" + os.path.abspath(enclave)
        security = f"""
    <Security>
      <Authentication>
        <Library path="dds_security_auth" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>{e}/identity_ca.cert.pem</IdentityCA>
        <IdentityCertificate>{e}/cert.pem</IdentityCertificate>
        <PrivateKey>{e}/key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="dds_security_ac" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <Governance>{e}/governance.p7s</Governance>
        <PermissionsCA>{e}/permissions_ca.cert.pem</PermissionsCA>
        <Permissions>{e}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="dds_security_crypto" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>"""
    return f"""<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers><Peer address="127.0.0.1"/></Peers>
    </Discovery>
    <Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>{security}
  </Domain>
</CycloneDDS>"""


class _MetaSer(ctypes.Structure):
    _fields_ = [("data", ctypes.c_void_p), ("sz", ctypes.c_uint32)]


class _TopicDescriptor(ctypes.Structure):  # dds_topic_descriptor_t of Cyclone DDS 0.10
    _fields_ = [
        ("m_size", ctypes.c_uint32), ("m_align", ctypes.c_uint32), ("m_flagset", ctypes.c_uint32),
        ("m_nkeys", ctypes.c_uint32), ("m_typename", ctypes.c_char_p), ("m_keys", ctypes.c_void_p),
        ("m_nops", ctypes.c_uint32), ("m_ops", ctypes.POINTER(ctypes.c_uint32)),
        ("m_meta", ctypes.c_char_p), ("type_information", _MetaSer), ("type_mapping", _MetaSer),
        ("restrict_data_representation", ctypes.c_uint32),
    ]


class Cyclone:
    """One participant of Cyclone DDS on `domain`, a struct { octet value; } type."""

    def __init__(self, domain, enclave):
        lib = ctypes.CDLL(CYCLONE_LIB)
        lib.dds_create_domain.argtypes = [ctypes.c_uint32, ctypes.c_char_p]
        lib.dds_create_participant.argtypes = [ctypes.c_uint32, ctypes.c_void_p, ctypes.c_void_p]
        lib.dds_create_topic.argtypes = [ctypes.c_int32, ctypes.c_void_p, ctypes.c_char_p,
                                         ctypes.c_void_p, ctypes.c_void_p]
        lib.dds_create_writer.argtypes = [ctypes.c_int32, ctypes.c_int32, ctypes.c_void_p, ctypes.c_void_p]
        lib.dds_create_reader.argtypes = [ctypes.c_int32, ctypes.c_int32, ctypes.c_void_p, ctypes.c_void_p]
        lib.dds_write.argtypes = [ctypes.c_int32, ctypes.c_void_p]
        lib.dds_take.argtypes = [ctypes.c_int32, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t,
                                 ctypes.c_uint32]
        lib.dds_delete.argtypes = [ctypes.c_int32]
        self.lib = lib
        # DDS_OP_ADR | DDS_OP_TYPE_1BY, offset 0; DDS_OP_RTS
        self._ops = (ctypes.c_uint32 * 3)(0x01010000, 0, 0)
        self._desc = _TopicDescriptor(1, 1, 0, 0, b"sigmaplan::security_probe::Octet_", None, 2,
                                      self._ops, b"", _MetaSer(None, 0), _MetaSer(None, 0), 0)
        self.domain = lib.dds_create_domain(domain, cyclone_config(enclave).encode())
        if self.domain < 0:
            raise RuntimeError(f"dds_create_domain: {self.domain}")
        self.participant = lib.dds_create_participant(domain, None, None)
        if self.participant < 0:
            raise RuntimeError(f"dds_create_participant: {self.participant}")
        self._topics = {}

    def topic(self, name):
        if name not in self._topics:
            self._topics[name] = self.lib.dds_create_topic(self.participant, ctypes.byref(self._desc),
                                                           name.encode(), None, None)
        return self._topics[name]

    def writer(self, name):
        t = self.topic(name)
        return t if t < 0 else self.lib.dds_create_writer(self.participant, t, None, None)

    def reader(self, name):
        t = self.topic(name)
        return t if t < 0 else self.lib.dds_create_reader(self.participant, t, None, None)

    def write(self, writer, value):
        v = ctypes.c_uint8(value)
        return self.lib.dds_write(writer, ctypes.byref(v))

    def take(self, reader):
        """The values of the valid samples now in the reader."""
        sample = ctypes.c_uint8(0)
        buf = (ctypes.c_void_p * 1)(ctypes.addressof(sample))
        info = ctypes.create_string_buffer(256)  # one dds_sample_info_t (valid_data at offset 12)
        got = []
        while self.lib.dds_take(reader, buf, info, 1, 1) > 0:
            if info.raw[12] != 0:
                got.append(sample.value)
        return got

    def close(self):
        self.lib.dds_delete(self.domain)


def child(argv):
    """Child modes: probe DOMAIN ENCLAVE TOPIC...; write DOMAIN ENCLAVE|- TOPIC VALUE SECONDS;
    read DOMAIN ENCLAVE|- TOPIC SECONDS."""
    mode, domain, enclave = argv[0], int(argv[1]), (None if argv[2] == "-" else argv[2])
    try:
        dds = Cyclone(domain, enclave)
    except RuntimeError as e:
        print("ERROR " + str(e), flush=True)
        return 1
    if mode == "probe":
        for topic in argv[3:]:
            print(f"{topic} {int(dds.writer(topic) > 0)} {int(dds.reader(topic) > 0)}", flush=True)
    elif mode == "write":
        topic, value, seconds = argv[3], int(argv[4]), float(argv[5])
        w = dds.writer(topic)
        if w < 0:
            print(f"ERROR dds_create_writer: {w}", flush=True)
            return 1
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            dds.write(w, value)
            time.sleep(0.05)
    elif mode == "read":
        topic, seconds = argv[3], float(argv[4])
        r = dds.reader(topic)
        if r < 0:
            print(f"ERROR dds_create_reader: {r}", flush=True)
            return 1
        seen = set()
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            seen.update(dds.take(r))
            time.sleep(0.05)
        print("SEEN " + " ".join(str(v) for v in sorted(seen)), flush=True)
    dds.close()
    return 0


# ---- the test ----
class Checks:
    def __init__(self):
        self.count = 0
        self.failed = 0

    def __call__(self, ok, what, detail=""):
        self.count += 1
        if ok:
            print("ok   " + what)
        else:
            self.failed += 1
            print("FAIL " + what + (("\n     " + detail) if detail else ""))


def grants(enclave):
    root = ET.parse(os.path.join(enclave, "permissions.xml")).getroot()
    got = {"publish": set(), "subscribe": set()}
    for kind in got:
        for t in root.findall(f"permissions/grant/allow_rule/{kind}/topics/topic"):
            got[kind].add(t.text.strip())
    return got


CHILDREN = []  # every process this test started: stopped at the end, whatever happened


def run_child(args):
    p = subprocess.Popen([sys.executable, os.path.abspath(__file__), "--child", *args],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    CHILDREN.append(p)
    return p


def stop_children():
    for p in CHILDREN:
        if p.poll() is None:
            p.kill()
            p.wait()


def cyclone_available():
    try:
        ctypes.CDLL(CYCLONE_LIB)
    except OSError:
        return False, f"{CYCLONE_LIB} not found"
    for p in ("auth", "ac", "crypto"):
        if not os.path.exists(f"{CYCLONE_PLUGIN_DIR}/libdds_security_{p}.so"):
            return False, f"{CYCLONE_PLUGIN_DIR}/libdds_security_{p}.so not found"
    return True, ""


def cyclone_checks(check, ks, other_ks, roles, domain):
    enclave = lambda k, r: os.path.join(k, "enclaves", "sigmaplan", r)
    universe = set()
    for r in roles:
        g = grants(enclave(ks, r))
        universe |= g["publish"] | g["subscribe"]
    universe = sorted(universe) + [OUTSIDER_TOPIC]
    print(f"-- Cyclone DDS: each enclave creates a writer and a reader on each of {len(universe)} topics")
    procs = {r: run_child(["probe", str(domain), enclave(ks, r), *universe]) for r in roles}
    for r, p in procs.items():
        out, err = p.communicate(timeout=60)
        g = grants(enclave(ks, r))
        if out.startswith("ERROR"):
            check(False, f"cyclone: /sigmaplan/{r} joins domain {domain} with security", out + err)
            continue
        check(True, f"cyclone: /sigmaplan/{r} joins domain {domain} with security")
        results = dict((line.split()[0], line.split()[1:]) for line in out.splitlines() if line.strip())
        wrong = []
        for t in universe:
            w, rd = results.get(t, ["?", "?"])
            if w != str(int(t in g["publish"])) or rd != str(int(t in g["subscribe"])):
                wrong.append(f"{t}: writer {w} reader {rd}, granted publish {int(t in g['publish'])} "
                             f"subscribe {int(t in g['subscribe'])}")
        check(not wrong, f"cyclone: /sigmaplan/{r} may create exactly its {len(g['publish'])} writers and "
              f"{len(g['subscribe'])} readers, none on the other topics", "; ".join(wrong))
    # Negative control: permissions of another role.
    bad = tempfile.mkdtemp(prefix="enclave_")
    try:
        for f in os.listdir(enclave(ks, "planner")):
            shutil.copy(os.path.join(enclave(ks, "planner"), f), bad)
        shutil.copy(os.path.join(enclave(ks, "tracker"), "permissions.p7s"), bad)
        p = run_child(["probe", str(domain), bad, "rt/cmd_vel"])
        out, err = p.communicate(timeout=60)
        check(out.startswith("ERROR"), "cyclone: the planner's certificate with the tracker's permissions is refused",
              out + err)
    finally:
        shutil.rmtree(bad)

    print("-- Cyclone DDS: rt/cmd_vel from the planner (7), another keystore's planner (9), "
          "a participant without security (5)")
    seconds = 6.0
    readers = {
        "simulator": run_child(["read", str(domain), enclave(ks, "simulator"), "rt/cmd_vel", str(seconds)]),
        "unsecured": run_child(["read", str(domain), "-", "rt/cmd_vel", str(seconds)]),
    }
    time.sleep(0.3)
    writers = [
        run_child(["write", str(domain), enclave(ks, "planner"), "rt/cmd_vel", "7", str(seconds - 1)]),
        run_child(["write", str(domain), enclave(other_ks, "planner"), "rt/cmd_vel", "9", str(seconds - 1)]),
        run_child(["write", str(domain), "-", "rt/cmd_vel", "5", str(seconds - 1)]),
    ]
    seen = {}
    for name, p in readers.items():
        out, err = p.communicate(timeout=60)
        line = [l for l in out.splitlines() if l.startswith(("SEEN", "ERROR"))]
        seen[name] = line[0] if line else "no output: " + err[-500:]
    for p in writers:
        p.communicate(timeout=60)
    check(seen["simulator"] == "SEEN 7", "cyclone: the simulator gets the planner's rt/cmd_vel and nothing from "
          "another keystore's planner or an unsecured writer", seen["simulator"])
    check(seen["unsecured"] == "SEEN 5", "cyclone: a participant without security gets nothing from the planner "
          "or another keystore's planner (only the other unsecured writer's 5)", seen["unsecured"])


def fast_profile(enclave):
    props = [
        ("dds.sec.auth.plugin", "builtin.PKI-DH"),
        ("dds.sec.auth.builtin.PKI-DH.identity_ca", f"file://{enclave}/identity_ca.cert.pem"),
        ("dds.sec.auth.builtin.PKI-DH.identity_certificate", f"file://{enclave}/cert.pem"),
        ("dds.sec.auth.builtin.PKI-DH.private_key", f"file://{enclave}/key.pem"),
        ("dds.sec.access.plugin", "builtin.Access-Permissions"),
        ("dds.sec.access.builtin.Access-Permissions.permissions_ca", f"file://{enclave}/permissions_ca.cert.pem"),
        ("dds.sec.access.builtin.Access-Permissions.governance", f"file://{enclave}/governance.p7s"),
        ("dds.sec.access.builtin.Access-Permissions.permissions", f"file://{enclave}/permissions.p7s"),
        ("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"),
    ]
    body = "\n".join(f"            <property><name>{n}</name><value>{v}</value></property>" for n, v in props)
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="secure" is_default_profile="true">
      <rtps>
        <propertiesPolicy>
          <properties>
{body}
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
"""


def fast_start(enclave, port, workdir):
    """Starts fast-discovery-server with the enclave's security properties."""
    profile = os.path.join(workdir, f"fastdds_{port}.xml")
    pathlib.Path(profile).write_text(fast_profile(enclave))
    p = subprocess.Popen([FAST_DISCOVERY_SERVER, "-i", "0", "-l", "127.0.0.1", "-p", str(port), "-x", profile],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    CHILDREN.append(p)
    return p


def fast_output(p, seconds):
    """The output of a fast-discovery-server run for `seconds` (then stopped, if it still runs)."""
    try:
        out, _ = p.communicate(timeout=seconds)
    except subprocess.TimeoutExpired:  # still running: it started
        p.terminate()
        try:
            out, _ = p.communicate(timeout=5)
        except subprocess.TimeoutExpired:
            p.kill()
            out, _ = p.communicate()
    return out


def fast_checks(check, ks, roles, workdir):
    print("-- Fast DDS 2.9: a participant with each enclave's dds.sec.* properties (fast-discovery-server)")
    enclave = lambda r: os.path.join(ks, "enclaves", "sigmaplan", r)
    bad = os.path.join(workdir, "bad_enclave")
    shutil.copytree(enclave("planner"), bad, symlinks=False)
    shutil.copy(os.path.join(enclave("tracker"), "permissions.p7s"), bad)
    runs = [(r, fast_start(enclave(r), 24611 + i, workdir)) for i, r in enumerate(roles)]
    bad_run = fast_start(bad, 24611 + len(roles), workdir)
    deadline = time.monotonic() + 4
    for r, p in runs:
        out = fast_output(p, max(0.1, deadline - time.monotonic()))
        check("Server is running" in out and "Error" not in out,
              f"fastdds: a participant with /sigmaplan/{r}'s identity, governance and permissions is created",
              out[-800:])
    out = fast_output(bad_run, max(0.1, deadline - time.monotonic()))
    check("Server is running" not in out and "Cannot create participant" in out,
          "fastdds: the planner's certificate with the tracker's permissions is refused", out[-800:])


def main(argv):
    if argv[:1] == ["--child"]:
        return child(argv[1:])
    here = pathlib.Path(__file__).resolve().parent
    src = pathlib.Path(argv[0]) if argv else here.parent.parent
    domain = int(argv[1]) if len(argv) > 1 else 161
    make_keystore = src / "deploy" / "security" / "make_keystore.sh"
    cyclone_ok, cyclone_why = cyclone_available()
    fast_ok = shutil.which(FAST_DISCOVERY_SERVER) is not None
    if not cyclone_ok and not fast_ok:
        print(f"SKIP: no Cyclone DDS ({cyclone_why}) and no {FAST_DISCOVERY_SERVER} (fastdds-tools)")
        return 77
    check = Checks()
    with tempfile.TemporaryDirectory() as tmp:
        ks = os.path.join(tmp, "keystore")
        other = os.path.join(tmp, "other_keystore")
        for k in (ks, other):
            subprocess.run([str(make_keystore), k, "--domain", str(domain), "--robot", "--operator"],
                           check=True, stdout=subprocess.DEVNULL)
        roles = sorted(os.listdir(os.path.join(ks, "enclaves", "sigmaplan")))
        print(f"keystore with {len(roles)} enclaves on domain {domain}: {' '.join(roles)}")
        try:
            if cyclone_ok:
                cyclone_checks(check, ks, other, roles, domain)
            else:
                print(f"-- Cyclone DDS: not checked ({cyclone_why})")
            if fast_ok:
                fast_checks(check, ks, roles, tmp)
            else:
                print(f"-- Fast DDS: not checked ({FAST_DISCOVERY_SERVER} not found)")
        finally:
            stop_children()
    print(f"dds_security_test: {check.count} checks, {check.failed} failed")
    return 1 if check.failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
