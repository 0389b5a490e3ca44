"""lenswave.open(url): a store over HTTP reads as its file does. nginx
(Debian's) serves a temporary folder on 127.0.0.1 and logs each request;
tests/store/remote/ has the C++ fixture with TLS and faults."""
import os
import shutil
import socket
import subprocess
import time

import numpy as np
import pytest

from conftest import smooth_image


@pytest.fixture
def server(tmp_path):
    nginx = shutil.which("nginx") or "/usr/sbin/nginx"
    assert os.path.exists(nginx), "nginx is not installed (tools/install_deps.sh installs it)"
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    root, logs = tmp_path / "root", tmp_path / "logs"
    root.mkdir()
    logs.mkdir()
    conf = tmp_path / "nginx.conf"
    user = "user root;\n" if os.geteuid() == 0 else ""
    conf.write_text(
        f"{user}worker_processes 1;\npid {tmp_path}/nginx.pid;\nerror_log {logs}/error.log warn;\n"
        "events { worker_connections 64; }\n"
        f"http {{ log_format lw '$status|$http_range|$http_authorization'; access_log {logs}/access.log lw;\n"
        f"  client_body_temp_path {tmp_path}; proxy_temp_path {tmp_path}; fastcgi_temp_path {tmp_path};\n"
        f"  uwsgi_temp_path {tmp_path}; scgi_temp_path {tmp_path};\n"
        f"  server {{ listen 127.0.0.1:{port}; root {root}; }} }}\n")
    p = subprocess.Popen([nginx, "-p", str(tmp_path), "-c", str(conf), "-g", "daemon off;"])
    for _ in range(200):
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.1).close()
            break
        except OSError:
            time.sleep(0.025)
    yield f"http://127.0.0.1:{port}", root, logs / "access.log"
    p.terminate()
    p.wait()


def log_lines(path):
    time.sleep(0.2)  # nginx logs a request after sending its response
    return [line.split("|") for line in path.read_text().splitlines()]


def test_open_url_reads_as_the_file(lenswave, server):
    base, root, log = server
    a = smooth_image(96, 128, 3, np.uint8)
    lenswave.build(a, root / "s.lws", levels=3, axes="yxc")
    local = lenswave.open(root / "s.lws")
    remote = lenswave.open(base + "/s.lws", headers=["Authorization: Bearer py-token"])
    assert np.array_equal(remote.reconstruct(0), local.reconstruct(0))
    assert np.array_equal(remote.roi(2, 3, 2, 8, 2, 0, 1.0), local.roi(2, 3, 2, 8, 2, 0, 1.0))
    lines = log_lines(log)
    assert lines[0][:2] == ["206", "bytes=-262144"]  # one suffix range opens it; no HEAD
    assert all(line[2] == "Bearer py-token" for line in lines)


def test_url_errors_name_the_url(lenswave, server):
    base, _, _ = server
    with pytest.raises(lenswave.Error) as e:
        lenswave.open(base + "/missing.lws")
    assert str(e.value) == base + "/missing.lws: HTTP 404 (not found)"
    with pytest.raises(lenswave.Error) as e:
        lenswave.open(base.replace("http://", "http://me:py-secret@") + "/missing.lws")
    assert "py-secret" not in str(e.value) and "me:***@" in str(e.value)
    with pytest.raises(ValueError):
        lenswave.open(base + "/s.lws", headers=["no colon"])
