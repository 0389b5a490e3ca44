#!/usr/bin/env bash
# Installs the Python module built in build/ (tools/build.sh) for Debian's
# /usr/bin/python3: a copy in its site directory for local packages
# (/usr/local/lib/python3.X/dist-packages, which dpkg leaves alone), so
# `import lenswave` works from anywhere and keeps working when build/ is
# cleaned or rebuilt with other options. Rerun it after a rebuild.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --install build --component python >/dev/null
cd /
/usr/bin/python3 -c "import lenswave; print('python3: import lenswave ->', lenswave.__file__)"
