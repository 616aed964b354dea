#!/usr/bin/env bash
# python_client.sh BIN SCENE REPO: the Python client (client/python) against a real
# magfiltd with bearer tokens, on loopback: client/python/tests/roundtrip.py.
BIN=$1
SCENE=$2
REPO=$3
source "$(dirname "$0")/e2e_lib.sh"
py=/usr/bin/python3
# what the client imports (its stubs come from Debian's protoc and grpc_python_plugin)
$py -c "import grpc, google.protobuf" 2>/dev/null ||
  fail "python3-grpcio / python3-protobuf missing (deploy/packages.txt; ./deploy/test.sh installs them)"
printf 'alice tok-alice-0123456789\nbob tok-bob-0123456789ab\n' >"$WORK/tokens"
chmod 600 "$WORK/tokens"
start_daemon 127.0.0.1:0 "$WORK/daemon.log" --auth-tokens "$WORK/tokens"
XDG_CACHE_HOME="$WORK/cache" MAGFILT_PROTO_DIR="$REPO/proto" \
  $py "$REPO/client/python/tests/roundtrip.py" "$SERVER" "$SCENE" tok-alice-0123456789 ||
  fail "python round trip"
