#!/usr/bin/env python3
"""End-to-end check of the seekd binary as a grpcurl user and a seekctl user meet it.

Starts seekd on a free loopback port with a fresh SQLite file, imports the arena with seekctl,
then uses gRPC server reflection (the path grpcurl takes) to list the services, fetch their
descriptors and call ListMaps with messages built from those descriptors alone; checks
`seekctl health`. Ends with SIGTERM and checks for a clean exit. Then the same binaries with
tokens required: `seekd token create` offline, seekctl with --token / SEEKD_TOKEN, and the
exit codes for a missing token (5) and a role too low (6).
"""
import argparse
import importlib.util
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import zlib

import grpc
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from processes import check, fail  # noqa: E402


def check_categories(seekctl):
    """Objects found by category: set at creation and later, shown by the list, refused when
    unknown."""
    r = seekctl("object", "create", "mum", "--categories", "person")
    check(r.returncode == 0 and "found as person" in r.stdout, f"object create: {r.stdout} {r.stderr}")
    r = seekctl("object", "categories", "glasses", "box,bottle")
    check(r.returncode == 0 and "is found as box, bottle" in r.stdout,
          f"object categories: {r.stdout} {r.stderr}")
    r = seekctl("object", "categories", "glasses", "spectacles")
    check(r.returncode == 1 and "INVALID_ARGUMENT" in r.stderr and "known: mug" in r.stderr,
          f"an unknown category: {r.stderr}")
    r = seekctl("object", "list")
    rows = {line.split()[1]: line for line in r.stdout.splitlines()[1:] if line.strip()}
    check("person" in rows.get("mum", "") and "box, bottle" in rows.get("glasses", ""),
          f"object list: {r.stdout}")
    r = seekctl("object", "categories", "glasses")
    check(r.returncode == 0 and "has no category" in r.stdout, f"clearing: {r.stdout} {r.stderr}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seekd", required=True)
    parser.add_argument("--seekctl", required=True)
    parser.add_argument("--data", required=True)
    parser.add_argument("--grpc-proto", required=True)
    args = parser.parse_args()

    work = tempfile.mkdtemp(prefix="seekd-reflection-")
    try:
        run(args, work)
        run_with_tokens(args, work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("1 passed, 0 failed")


def run(args, work):
    # Python classes for the reflection protocol, generated from Debian's grpc-proto.
    protoc = shutil.which("protoc") or "/usr/bin/protoc"
    subprocess.run([protoc, f"--proto_path={args.grpc_proto}", f"--python_out={work}",
                    "grpc/reflection/v1alpha/reflection.proto"], check=True)
    # Loaded by path: the name 'grpc' is grpcio's package.
    spec = importlib.util.spec_from_file_location(
        "reflection_pb2", os.path.join(work, "grpc/reflection/v1alpha/reflection_pb2.py"))
    reflection_pb2 = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(reflection_pb2)

    server = subprocess.Popen([args.seekd, "--listen", "127.0.0.1:0",
                               "--http-listen", "127.0.0.1:0", "--anonymous", "admin",
                               "--db", os.path.join(work, "seekd.db")],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        port = None
        log = []
        for line in server.stdout:
            log.append(line)
            m = re.search(r"listening on .* \(port (\d+)\)", line)
            if m:
                port = int(m.group(1))
                break
        check(port, "seekd did not report its port: " + "".join(log))
        address = f"127.0.0.1:{port}"

        def seekctl(*argv):
            return subprocess.run([args.seekctl, "--server", address, *argv],
                                  capture_output=True, text=True, timeout=30)

        r = seekctl("map", "import", "arena", os.path.join(args.data, "arena.yaml"))
        check(r.returncode == 0, f"seekctl map import failed: {r.stderr}")
        r = seekctl("location", "import", "arena", os.path.join(args.data, "arena.geojson"))
        check(r.returncode == 0, f"seekctl location import failed: {r.stderr}")
        r = seekctl("map", "show", "arena")
        check(r.returncode == 0 and "5 location(s)" in r.stdout and "side table" in r.stdout,
              f"seekctl map show: {r.stdout} {r.stderr}")
        r = seekctl("map", "show", "attic")
        check(r.returncode == 1 and "NOT_FOUND" in r.stderr and "attic" in r.stderr,
              f"seekctl should report NOT_FOUND: rc={r.returncode} {r.stderr}")
        r = seekctl("location", "import", "arena", os.path.join(args.data, "arena.geojson"))
        check(r.returncode == 1 and "ALREADY_EXISTS" in r.stderr, f"reimport: {r.stderr}")
        check_images(seekctl, args, work)
        r = seekctl("where", "glasses")
        check(r.returncode == 0 and "glasses: never seen on map map-1" in r.stdout
              and "side table" in r.stdout and "learned from 0 past searches" in r.stdout,
              f"seekctl where: {r.stdout} {r.stderr}")
        r = seekctl("where", "umbrella")
        check(r.returncode == 1 and "NOT_FOUND" in r.stderr, f"seekctl where umbrella: {r.stderr}")
        check_categories(seekctl)

        channel = grpc.insecure_channel(address)
        reflect = channel.stream_stream(
            "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
            request_serializer=reflection_pb2.ServerReflectionRequest.SerializeToString,
            response_deserializer=reflection_pb2.ServerReflectionResponse.FromString)

        def ask(**kwargs):
            responses = list(reflect(iter([reflection_pb2.ServerReflectionRequest(**kwargs)]),
                                     timeout=10))
            check(len(responses) == 1, "expected one reflection response")
            return responses[0]

        listed = {s.name for s in ask(list_services="").list_services_response.service}
        for service in ["seekd.v1.MapService", "seekd.v1.LocationService",
                        "seekd.v1.ObjectService", "grpc.health.v1.Health"]:
            check(service in listed, f"{service} not listed by reflection: {sorted(listed)}")

        pool = descriptor_pool.DescriptorPool()
        seen = set()
        for symbol in ["seekd.v1.MapService", "grpc.health.v1.Health"]:
            response = ask(file_containing_symbol=symbol)
            check(response.HasField("file_descriptor_response"),
                  f"no descriptor for {symbol}: {response}")
            files = [descriptor_pb2.FileDescriptorProto.FromString(b)
                     for b in response.file_descriptor_response.file_descriptor_proto]
            # Add dependencies before dependants; the well-known types come from the default pool.
            pending = [f for f in files if f.name not in seen]
            while pending:
                progressed = False
                for f in list(pending):
                    if all(d in seen or d.startswith("google/protobuf/") for d in f.dependency):
                        for d in f.dependency:
                            if d.startswith("google/protobuf/") and d not in seen:
                                fd = descriptor_pool.Default().FindFileByName(d)
                                proto = descriptor_pb2.FileDescriptorProto()
                                fd.CopyToProto(proto)
                                pool.Add(proto)
                                seen.add(d)
                        pool.Add(f)
                        seen.add(f.name)
                        pending.remove(f)
                        progressed = True
                check(progressed, f"unresolvable dependencies: {[f.name for f in pending]}")

        service = pool.FindServiceByName("seekd.v1.MapService")
        method = service.FindMethodByName("ListMaps")
        factory = message_factory.MessageFactory(pool)
        request_class = factory.GetPrototype(method.input_type)
        response_class = factory.GetPrototype(method.output_type)
        list_maps = channel.unary_unary("/seekd.v1.MapService/ListMaps",
                                        request_serializer=request_class.SerializeToString,
                                        response_deserializer=response_class.FromString)
        maps = list_maps(request_class(), timeout=10)
        check([m.name for m in maps.maps] == ["arena"], f"ListMaps via reflection: {maps}")
        check(maps.maps[0].width == 200 and maps.maps[0].location_count == 5, str(maps))

        health = pool.FindServiceByName("grpc.health.v1.Health").FindMethodByName("Check")
        hreq = factory.GetPrototype(health.input_type)
        hresp = factory.GetPrototype(health.output_type)
        check_call = channel.unary_unary("/grpc.health.v1.Health/Check",
                                         request_serializer=hreq.SerializeToString,
                                         response_deserializer=hresp.FromString)
        check(check_call(hreq(), timeout=10).status == 1, "health is not SERVING")
        channel.close()

        # seekctl health is what container health checks run: 0 only when SERVING.
        r = seekctl("health")
        check(r.returncode == 0 and r.stdout.strip() == "SERVING", f"seekctl health: {r}")
        r = seekctl("health", "--service", "seekd.v1.NoSuchService")
        check(r.returncode == 1 and "NOT_FOUND" in r.stderr, f"unknown service: {r}")

        server.send_signal(signal.SIGTERM)
        rest = server.communicate(timeout=20)[0]
        check(server.returncode == 0, f"seekd exited with {server.returncode}")
        check("database closed" in rest, f"no clean shutdown in the log: {rest}")
        r = seekctl("--timeout", "1", "health")
        check(r.returncode == 3 and "cannot reach seekd" in r.stderr, f"health when down: {r}")
    finally:
        if server.poll() is None:
            server.kill()
            server.wait()


def plain_png(path, side=64):
    rows = b"".join(b"\x00" + b"\xff" * side for _ in range(side))
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", side, side, 8, 0, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


def check_images(seekctl, args, work):
    # Reference photos: a textured one is stored, a plain one is refused with the reason.
    photo = os.path.join(args.data, "images", "objects", "glasses.jpg")
    r = seekctl("object", "image", "add", "glasses", photo)
    check(r.returncode == 0 and "added img-1 to glasses" in r.stdout and "features" in r.stdout,
          f"seekctl object image add: {r.stdout} {r.stderr}")
    blank = os.path.join(work, "blank.png")
    plain_png(blank)
    r = seekctl("object", "image", "add", "glasses", blank)
    check(r.returncode == 1 and "INVALID_ARGUMENT" in r.stderr and "features" in r.stderr,
          f"a plain photo should be refused: rc={r.returncode} {r.stderr}")
    r = seekctl("object", "image", "list", "glasses")
    check(r.returncode == 0 and "img-1" in r.stdout and "image/jpeg" in r.stdout
          and r.stdout.count("img-") == 1, f"seekctl object image list: {r.stdout} {r.stderr}")
    r = seekctl("search", "photo", "search-9", "--event", "3", "-o", os.path.join(work, "x.jpg"))
    check(r.returncode == 1 and "NOT_FOUND" in r.stderr, f"seekctl search photo: {r.stderr}")
    r = seekctl("object", "image", "delete", "img-1")
    check(r.returncode == 0 and "deleted img-1" in r.stdout, f"image delete: {r.stdout} {r.stderr}")


def start_seekd(args, *argv):
    server = subprocess.Popen([args.seekd, "--listen", "127.0.0.1:0",
                               "--http-listen", "127.0.0.1:0", *argv],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log = []
    for line in server.stdout:
        log.append(line)
        m = re.search(r"listening on .* \(port (\d+)\)", line)
        if m:
            return server, int(m.group(1))
    fail("seekd did not report its port: " + "".join(log))


def run_with_tokens(args, work):
    db = os.path.join(work, "tokens.db")
    made = subprocess.run([args.seekd, "token", "create", "--db", db, "--name", "first-admin",
                           "--role", "admin"], capture_output=True, text=True, timeout=30)
    check(made.returncode == 0, f"seekd token create: {made.stderr}")
    admin = made.stdout.strip()
    check(re.fullmatch(r"seekd_\d+_[0-9a-f]{64}", admin), f"not a token on stdout: {made.stdout!r}")
    server, port = start_seekd(args, "--db", db)
    try:
        def seekctl(*argv, token=None):
            env = dict(os.environ)
            env.pop("SEEKD_TOKEN", None)
            if token:
                env["SEEKD_TOKEN"] = token
            return subprocess.run([args.seekctl, "--server", f"127.0.0.1:{port}", *argv],
                                  capture_output=True, text=True, timeout=30, env=env)

        r = seekctl("map", "list")
        check(r.returncode == 5 and "UNAUTHENTICATED" in r.stderr, f"no token: {r}")
        r = seekctl("map", "import", "arena", os.path.join(args.data, "arena.yaml"), token=admin)
        check(r.returncode == 0, f"import as admin (SEEKD_TOKEN): {r.stderr}")
        r = seekctl("--token", admin, "token", "create", "kitchen-tablet", "--role", "viewer")
        check(r.returncode == 0 and "kitchen-tablet" in r.stdout, f"token create: {r}")
        viewer = r.stdout.strip().splitlines()[-1]
        r = seekctl("map", "list", token=viewer)
        check(r.returncode == 0 and "arena" in r.stdout, f"list as viewer: {r}")
        r = seekctl("map", "delete", "arena", token=viewer)
        check(r.returncode == 6 and "PERMISSION_DENIED" in r.stderr, f"delete as viewer: {r}")
        r = seekctl("token", "list", token=admin)
        check(r.returncode == 0 and viewer not in r.stdout and "kitchen-tablet" in r.stdout,
              f"token list: {r}")
        r = seekctl("health")
        check(r.returncode == 0, f"health needs no token: {r}")
    finally:
        server.send_signal(signal.SIGTERM)
        server.communicate(timeout=20)


if __name__ == "__main__":
    main()
