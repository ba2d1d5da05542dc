# Sourced by the scripts: the build settings every entry point shares.
# ccache keys on paths: rewrite those under the checkout as relative, so a fresh clone in
# another folder (as CI makes) reuses what an earlier build compiled.
repo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export CCACHE_BASEDIR="$repo_root"
export CCACHE_NOHASHDIR=1
export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-5G}
build_jobs=${GRASPD_BUILD_JOBS:-$(nproc)}
