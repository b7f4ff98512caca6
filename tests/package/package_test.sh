#!/usr/bin/env bash
# One step of the packaging tests (see CMakeLists.txt beside this file):
#   install      cmake --install into $WORK/prefix; the expected files are there
#   consumer     examples/consumer configured against $WORK/prefix only, built, run; GLB valid
#   python_venv  pip installs the package into a --system-site-packages venv; imported from
#                outside the repository, it is the venv's copy and writes a valid GLB
#   deb          cpack -G DEB; dpkg-deb -x into a temporary root; its CLI writes a sphere and
#                a preview, finding its data relative to itself
#   relocatable  no source or build path is baked into the installed CLI or Python module
set -euo pipefail
step=$1
src=${SUBDIVKIT_SOURCE_DIR:?}
build=${SUBDIVKIT_BUILD_DIR:?}
work=${SUBDIVKIT_PACKAGE_WORK:?}
cmake=${CMAKE_COMMAND:-cmake}
prefix=$work/prefix
validate() { node "$src/tools/gltf_validate.mjs" "$@"; }
fail() { echo "package_test $step: $*" >&2; exit 1; }

case $step in
install)
    rm -rf "$prefix"
    "$cmake" --install "$build" --prefix "$prefix" >/dev/null
    for f in bin/subdivkit lib/libsubdivkit_core.a include/subdivkit/core/mesh.h \
             include/subdivkit/version.h lib/cmake/subdivkit/subdivkitConfig.cmake \
             lib/cmake/subdivkit/subdivkitConfigVersion.cmake \
             lib/cmake/subdivkit/subdivkitTargets.cmake share/subdivkit/plot_compare.py; do
        [ -e "$prefix/$f" ] || fail "missing $f in the installed prefix"
    done
    # The installed targets name no vendor alias a consumer lacks, and no build-tree path.
    ! grep -q 'vendor::' "$prefix"/lib/cmake/subdivkit/subdivkitTargets*.cmake ||
        fail "the exported targets mention vendor:: aliases"
    ! grep -qF "$src/" "$prefix"/lib/cmake/subdivkit/*.cmake || fail "exported targets name $src"
    echo "installed into $prefix"
    ;;
consumer)
    rm -rf "$work/consumer"
    # Only the temporary prefix is searched; the build tree is never registered or named.
    "$cmake" -S "$src/examples/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
             -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >/dev/null
    grep -q "subdivkit_DIR:PATH=$prefix/lib/cmake/subdivkit" "$work/consumer/CMakeCache.txt" ||
        fail "the consumer did not find subdivkit in $prefix"
    "$cmake" --build "$work/consumer" >/dev/null
    "$work/consumer/icosphere" "$work/consumer/icosphere.glb"
    validate "$work/consumer/icosphere.glb"
    ;;
python_venv)
    venv=$work/venv
    rm -rf "$venv"
    /usr/bin/python3 -m venv --system-site-packages "$venv"
    # Reuses this build's module (SUBDIVKIT_BUILD_DIR); no index is asked for anything.
    (cd "$src" && SUBDIVKIT_BUILD_DIR=$build "$venv/bin/python" -m pip install -q \
        --no-build-isolation --no-deps --no-index .)
    out=$work/venv-run
    rm -rf "$out" && mkdir -p "$out"
    (cd "$out" && env -u PYTHONPATH "$venv/bin/python" - <<'PY'
import pathlib, sys
import subdivkit
where = pathlib.Path(subdivkit.__file__).resolve()
assert where.is_relative_to(pathlib.Path(sys.prefix).resolve()), f"imported from {where}"
mesh = subdivkit.sphere(level=3)
assert mesh.faces.shape == (256, 3), mesh.faces.shape
subdivkit.write_gltf("venv.glb", mesh)
print("imported", subdivkit.__version__, "from", where)
PY
    )
    validate "$out/venv.glb"
    ;;
deb)
    rm -rf "$build/package" "$work/debroot"
    (cd "$build" && "${CPACK_COMMAND:-cpack}" -G DEB >/dev/null)
    deb=$(ls "$build"/package/subdivkit_*_amd64.deb) || fail "no subdivkit_<version>_amd64.deb"
    depends=$(dpkg-deb -f "$deb" Depends)
    echo "$(basename "$deb"): Depends: $depends"
    for lib in libtinygltf libopenmesh libosdcpu libfmt libc6; do
        grep -qi "$lib" <<<"$depends" || fail "Depends lacks $lib (computed by dpkg-shlibdeps)"
    done
    contents=$(dpkg-deb -c "$deb")
    for f in usr/bin/subdivkit usr/lib/libsubdivkit_core.a usr/include/subdivkit/version.h \
             usr/lib/cmake/subdivkit/subdivkitConfig.cmake usr/share/subdivkit/plot_compare.py; do
        grep -q " \./$f\$" <<<"$contents" || fail "$f not in the package"
    done
    grep -q '/dist-packages/subdivkit/_core' <<<"$contents" || fail "no Python module"
    dpkg-deb -x "$deb" "$work/debroot"
    cd "$work" && rm -f deb.glb deb.png
    "$work/debroot/usr/bin/subdivkit" sphere --level 3 -o deb.glb --preview deb.png
    validate deb.glb
    [ -s deb.png ] || fail "no preview written"
    # Data is found relative to the unpacked executable, not the source tree.
    [ -f "$work/debroot/usr/share/subdivkit/plot_compare.py" ] || fail "no plot script"
    ;;
relocatable)
    for f in "$prefix/bin/subdivkit" "$prefix"/lib/python3/dist-packages/subdivkit/_core*.so; do
        [ -e "$f" ] || continue
        for p in "$src" "$build"; do
            if grep -qaF "$p" "$f"; then
                fail "$(basename "$f") contains the path $p"
            fi
        done
    done
    # A short literal can hide in immediate operands, so the grep alone proves little: the real
    # check is behaviour. A copy of the prefix elsewhere, whose plot script is swapped for one
    # that leaves a mark, must run that copy's script, not the source tree's.
    moved=$work/moved
    rm -rf "$moved" && cp -a "$prefix" "$moved"
    cat > "$moved/share/subdivkit/plot_compare.py" <<'PY'
import sys
open(sys.argv[3], "w").write("plotted by the moved prefix\n")
PY
    rm -f "$work/moved.png"
    (cd "$work" && "$moved/bin/subdivkit" compare --levels 0-1 --schemes midpoint --bases tetrahedron \
        -o moved.csv --plot moved.png >/dev/null) || fail "the moved CLI failed"
    grep -q "plotted by the moved prefix" "$work/moved.png" ||
        fail "the moved CLI did not use the data beside it"
    ;;
*) fail "unknown step" ;;
esac
