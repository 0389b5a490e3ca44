#!/usr/bin/env bash
# A store over HTTP with 50 ms added to every request (nginx on 127.0.0.1,
# ngx.sleep in access_by_lua: netem is not available here), read as the
# viewer reads it: `lenswave bench store URL` prints the requests, bytes,
# waves and milliseconds of the open, a cold 512x512 window (32x32 at
# context level 4, 4 levels up), its neighbour and a prefetched slice step,
# for a 4096x2048 RGB store of 2 slices; then the same with 10% 503s.
#   usage: bench/remote_window.sh [WORK folder]    (default bench/out/remote)
#   QUICK=1: the 50 ms run only
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(realpath -m "${1:-bench/out/remote}")
lw=${LW:-build/cli/lenswave}
mkdir -p "$work/root" "$work/logs" "$work/tmp"
# Two 4096x2048 RGB slices: smooth fields plus noise, like photographs.
if [ ! -f "$work/root/store.lws" ]; then
  /usr/bin/python3 - "$work" <<'PY'
import sys, numpy as np
w, h = 4096, 2048
y, x = np.mgrid[0:h, 0:w].astype(np.float32)
for s in range(2):
    rng = np.random.default_rng(s)
    planes = [128 + 90 * np.sin(x * (0.003 + 0.001 * c) + s) * np.cos(y * 0.004 + c) + rng.normal(0, 6, (h, w))
              for c in range(3)]
    a = np.clip(np.stack(planes, -1), 0, 255).astype(np.uint8)
    with open(f"{sys.argv[1]}/slice{s}.ppm", "wb") as f:
        f.write(b"P6 %d %d 255\n" % (w, h))
        f.write(a.tobytes())
PY
  $lw build "$work/slice0.ppm" "$work/slice1.ppm" -o "$work/root/store.lws" --quiet
fi
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
mods=/usr/lib/nginx/modules
cat > "$work/nginx.conf" <<CONF
load_module $mods/ndk_http_module.so;
load_module $mods/ngx_http_lua_module.so;
$( [ "$(id -u)" = 0 ] && echo "user root;" )
worker_processes 1;
pid $work/nginx.pid;
error_log $work/logs/error.log warn;
events { worker_connections 512; }
http {
  log_format lw '\$request_method \$uri "\$http_range" \$status \$body_bytes_sent \$server_protocol';
  access_log $work/logs/access.log lw;
  client_body_temp_path $work/tmp; proxy_temp_path $work/tmp; fastcgi_temp_path $work/tmp;
  uwsgi_temp_path $work/tmp; scgi_temp_path $work/tmp;
  keepalive_requests 100000;
  server {
    listen 127.0.0.1:$port;
    location /slow/ { alias $work/root/; access_by_lua_block { ngx.sleep(0.05) } }
    location /flaky/ {
      alias $work/root/;
      access_by_lua_block {
        ngx.sleep(0.05)
        if math.random() < 0.1 then return ngx.exit(503) end
      }
    }
  }
}
CONF
: > "$work/logs/access.log"
nginx -p "$work" -c "$work/nginx.conf"
trap 'kill "$(cat "$work/nginx.pid")" 2>/dev/null || true' EXIT
sleep 0.3
ls -l "$work/root/store.lws"
args=(--context-level 4 --levels 4 --size 32 --windows 20)
echo "# 50 ms per request"
$lw bench store "http://127.0.0.1:$port/slow/store.lws" "${args[@]}"
echo "# nginx saw: $(wc -l < "$work/logs/access.log") requests, $(grep -c ' 206 ' "$work/logs/access.log") of them 206, $(grep -c '^HEAD' "$work/logs/access.log" || true) HEAD"
: > "$work/logs/access.log"
echo "# 50 ms per request and 10% 503s"
[ -n "${QUICK:-}" ] && exit 0
$lw bench store "http://127.0.0.1:$port/flaky/store.lws" "${args[@]}"
echo "# nginx saw: $(wc -l < "$work/logs/access.log") requests, $(grep -c ' 503 ' "$work/logs/access.log") of them 503"
echo "# the same store from the file"
$lw bench store "$work/root/store.lws" "${args[@]}"
