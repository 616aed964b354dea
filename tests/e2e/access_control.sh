#!/usr/bin/env bash
# access_control.sh BIN SCENE DEPLOY: the real magfiltd and magfilt over real TLS (certs
# from deploy/make-certs.sh), bearer tokens, job owners, a unix socket, and the start-up
# refusals (non-loopback without TLS, a world-readable tokens file). Loopback only.
BIN=$1
SCENE=$2
DEPLOY=$3
source "$(dirname "$0")/e2e_lib.sh"

ALICE=alice-token-0123456789abcdef
BOB=bob-token-0123456789abcdef
ROOT=root-token-0123456789abcdef
printf 'alice %s\nbob %s\n# the operator\nroot %s admin\n' "$ALICE" "$BOB" "$ROOT" >"$WORK/tokens"

# --- refusals at start, before anything listens.
chmod 644 "$WORK/tokens"
rc=0
"$BIN/magfiltd" --listen 127.0.0.1:0 --db "$WORK/r.db" --auth-tokens "$WORK/tokens" \
  >"$WORK/refuse1.log" 2>&1 || rc=$?
[[ $rc -eq 2 ]] || fail "world-readable tokens file: exit $rc, expected 2"
grep -q "readable or writable by other users" "$WORK/refuse1.log" || fail "no reason: $(cat "$WORK/refuse1.log")"
chmod 600 "$WORK/tokens"
rc=0
"$BIN/magfiltd" --listen 0.0.0.0:0 --db "$WORK/r.db" >"$WORK/refuse2.log" 2>&1 || rc=$?
[[ $rc -eq 2 ]] || fail "non-loopback without TLS: exit $rc, expected 2"
grep -q "refusing to serve 0.0.0.0:0 (not loopback) without TLS" "$WORK/refuse2.log" ||
  fail "no reason: $(cat "$WORK/refuse2.log")"
[[ ! -e "$WORK/r.db" ]] || fail "a refused start created the database"

# --- TLS + tokens on loopback.
bash "$DEPLOY/make-certs.sh" "$WORK/certs" >/dev/null
C=$WORK/certs
start_daemon 127.0.0.1:0 "$WORK/daemon.log" --auth-tokens "$WORK/tokens" \
  --tls-cert "$C/server.pem" --tls-key "$C/server.key"
grep -q "serving 127.0.0.1:0 (TLS)" "$WORK/daemon.log" || fail "no TLS line in the log"
as() { local tok=$1; shift; MAGFILT_TOKEN=$tok "$BIN/magfilt" --server "$SERVER" --tls-ca "$C/ca.pem" "$@"; }

expect_rc 1 "$BIN/magfilt" --server "$SERVER" --tls-ca "$C/ca.pem" list
grep -q "UNAUTHENTICATED\|requires a bearer token" "$WORK/err.txt" || fail "no token: $(cat "$WORK/err.txt")"
expect_rc 1 as wrong-token-0123456789abcdef list
grep -q "unknown token" "$WORK/err.txt" || fail "wrong token: $(cat "$WORK/err.txt")"
# the server's certificate is not trusted without the CA, and plaintext gets nowhere
# (no secure channel: exit 5, as for an unreachable daemon).
expect_rc 5 env MAGFILT_TOKEN=$ALICE "$BIN/magfilt" --server "$SERVER" --timeout 3 list
expect_rc 0 as "$ALICE" list

expect_rc 0 as "$ALICE" submit "$SCENE" --name alice-job
id=$(cat "$WORK/out.txt")
[[ "$id" =~ ^[0-9a-f]{16}$ ]] || fail "submit printed '$id'"
as "$ALICE" show "$id" --json | grep -q '"owner": "alice"' || fail "job does not record its owner"
expect_rc 1 as "$BOB" cancel "$id"
grep -q "belongs to alice" "$WORK/err.txt" || fail "bob cancel: $(cat "$WORK/err.txt")"
echo "$BOB" >"$WORK/bob.token"
expect_rc 1 "$BIN/magfilt" --server "$SERVER" --tls-ca "$C/ca.pem" --token-file "$WORK/bob.token" cancel "$id"
grep -q "belongs to alice" "$WORK/err.txt" || fail "bob cancel via --token-file: $(cat "$WORK/err.txt")"
expect_rc 0 as "$ALICE" cancel "$id"
for _ in $(seq 1 100); do
  [[ $(as "$ALICE" show "$id" --json | sed -n 's/^ *"state": "\([A-Z_]*\)".*/\1/p' | head -1) == CANCELLED ]] && break
  sleep 0.1
done
expect_rc 1 as "$BOB" delete "$id"
grep -q "belongs to alice" "$WORK/err.txt" || fail "bob delete: $(cat "$WORK/err.txt")"
expect_rc 0 as "$BOB" show "$id"
expect_rc 0 as "$ROOT" delete "$id"
expect_rc 3 as "$ALICE" show "$id"

# the log says who did what from where, and never holds a token.
grep -q "job $id: queued by alice@ipv4:127.0.0.1:" "$WORK/daemon.log" || fail "no 'queued by' line"
grep -q "CancelJob by bob@ipv4:127.0.0.1:.*belongs to alice" "$WORK/daemon.log" || fail "no denied line"
grep -q "job $id: deleted by root@ipv4:127.0.0.1:" "$WORK/daemon.log" || fail "no 'deleted by' line"
for t in "$ALICE" "$BOB" "$ROOT" wrong-token-0123456789abcdef; do
  grep -q -- "$t" "$WORK/daemon.log" && fail "a token is in the log"
done
kill -TERM "$DAEMON_PID"
wait "$DAEMON_PID" || fail "magfiltd exited non-zero on SIGTERM"

# --- mutual TLS: a client without a certificate is turned away at the handshake.
start_daemon 127.0.0.1:0 "$WORK/mtls.log" --tls-cert "$C/server.pem" --tls-key "$C/server.key" \
  --tls-client-ca "$C/ca.pem"
grep -q "(mutual TLS)" "$WORK/mtls.log" || fail "no mutual TLS line"
expect_rc 5 "$BIN/magfilt" --server "$SERVER" --tls-ca "$C/ca.pem" --timeout 3 list
expect_rc 0 "$BIN/magfilt" --server "$SERVER" --tls-ca "$C/ca.pem" --tls-cert "$C/client.pem" \
  --tls-key "$C/client.key" list
kill -TERM "$DAEMON_PID"
wait "$DAEMON_PID" || fail "magfiltd exited non-zero on SIGTERM"

# --- a unix socket with file permissions, tokens over local credentials.
start_daemon "unix:$WORK/magfiltd.sock" "$WORK/unix.log" --auth-tokens "$WORK/tokens" \
  --socket-mode 0600
[[ $(stat -c %a "$WORK/magfiltd.sock") == 600 ]] || fail "socket mode is $(stat -c %a "$WORK/magfiltd.sock")"
expect_rc 1 "$BIN/magfilt" --server "$SERVER" list
expect_rc 0 env MAGFILT_TOKEN=$ALICE "$BIN/magfilt" --server "$SERVER" list
kill -TERM "$DAEMON_PID"
wait "$DAEMON_PID" || fail "magfiltd exited non-zero on SIGTERM"
[[ ! -e "$WORK/magfiltd.sock" ]] || fail "the socket file outlived the daemon"

# --- the CLI never sends a token in plaintext over the network.
expect_rc 2 env MAGFILT_TOKEN=$ALICE "$BIN/magfilt" --server 192.0.2.1:50051 --insecure list
grep -q "refusing to send the token in plaintext" "$WORK/err.txt" || fail "plaintext token: $(cat "$WORK/err.txt")"
echo "ok: TLS, mutual TLS, tokens, owners, unix socket and start-up refusals"
