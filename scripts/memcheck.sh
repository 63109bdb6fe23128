#!/usr/bin/env bash
# valgrind memcheck of the packed FMUs (dist/*.fmu: the plant, the controller and the wind).
#
#   bash scripts/memcheck.sh [N | --cycles N] [--python] [--python-only] [--only ID]
#                            [--fmi3 | --both] [--help]
#
#   N, --cycles N  instantiate/setup/initialize/step/get/set/FMU-state/serialize/deserialize/
#                misuse/free cycles per FMU in the C driver tests/abi_suite/memcheck_driver.c
#                (dlopen of binaries/linux64/<id>.so), each ending with every entry point
#                called on the freed component (and, every 16th cycle, on a pointer into a
#                live handle and on random pointers): all must be fmi2Error with no read of
#                freed memory. Default 10000; CI uses a short N.
#   --python     also run the core cases of the ctypes suite (cases.CORE_PREFIXES) in one
#                Python process under valgrind; only errors and leaks with a frame in the
#                FMU binaries are counted (the interpreter's own are not the FMUs').
#   --python-only  only that.
#   --only ID    the C driver for one FMU only (QuadrotorPlant, QuadrotorController or
#                QuadrotorWind).
#   --fmi3       the FMI 3.0 FMUs (dist/fmi3/*.fmu) instead: the C driver
#                tests/abi_suite/memcheck_driver3.c (the same kind of cycles through the fmi3
#                functions, plus a discarded step, the unsupported functions, nValues and
#                no-variable-type misuse, and every 16th cycle an FMI 2.0 instance of the same
#                binary and another instance's FMU state), and with --python the FMI 3.0 core
#                cases (cases3.CORE_PREFIXES).
#   --both       FMI 2.0 and FMI 3.0, one after the other (one total).
#   --me-only    only the Model Exchange driver(s) below.
#   --no-me      without them.
#
# Model Exchange: when the plant is among the FMUs, also the C driver
# tests/abi_suite/memcheck_driver_me.c (N cycles of the plant instantiated for Model Exchange
# through fmi2Instantiate(fmi2ModelExchange) / fmi3InstantiateModelExchange: initialization,
# the event iteration, explicit-Euler integration with event indicators, time and state events
# and the touchdown's event update, FMU states in event and continuous-time mode, ME misuse,
# reset, free, every ME entry point on the freed instance), one run per FMI version ("ME
# driver ..." lines).
#
# valgrind: --leak-check=full --errors-for-leak-kinds=definite,indirect. Installs the Debian
# package valgrind with apt-get when it is missing (root). Prints one JSON line per run and
# a total; exits 1 when there is any invalid access, any definitely/indirectly lost byte or a
# driver failure.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
log() { printf '[memcheck] %s\n' "$*" >&2; }
# the C drivers' name of an FMU (their value references)
fmu_kind() {
    case "$1" in
        QuadrotorPlant) echo plant ;;
        QuadrotorController) echo controller ;;
        QuadrotorWind) echo wind ;;
        *) log "no C driver kind for $1"; exit 2 ;;
    esac
}

N=10000; PYTHON_CASES=0; C_DRIVER=1; IDS=(QuadrotorPlant QuadrotorController QuadrotorWind)
ME_DRIVER=1
next_only=0
VERSIONS=(2)
next_cycles=0
for a in "$@"; do
    if [ "$next_only" = 1 ]; then IDS=("$a"); next_only=0; continue; fi
    if [ "$next_cycles" = 1 ]; then a="${a#--cycles=}"; next_cycles=0; fi
    case "$a" in
        -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "${BASH_SOURCE[0]}"; exit 0 ;;
        --cycles) next_cycles=1 ;;
        --cycles=*) N="${a#--cycles=}" ;;
        --only) next_only=1 ;;
        --python) PYTHON_CASES=1 ;;
        --python-only) PYTHON_CASES=1; C_DRIVER=0; ME_DRIVER=0 ;;
        --fmi3) VERSIONS=(3) ;;
        --both) VERSIONS=(2 3) ;;
        --me-only) C_DRIVER=0; PYTHON_CASES=0; ME_DRIVER=1 ;;
        --no-me) ME_DRIVER=0 ;;
        ''|*[!0-9]*) log "unknown argument $a"; exit 2 ;;
        *) N="$a" ;;
    esac
done

if ! command -v valgrind >/dev/null 2>&1; then
    log "valgrind missing: installing the Debian package valgrind"
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update -q && $SUDO apt-get install -y -q valgrind
fi
PY="$ROOT/.venv/bin/python"; [ -x "$PY" ] || PY=python3

WORK="$(mktemp -d "${TMPDIR:-/tmp}/memcheck.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
for v in "${VERSIONS[@]}"; do
    if [ "$v" = 2 ]; then
        "$PY" -c "import sys; sys.path.insert(0, 'tests/abi_suite'); import fmi2; fmi2.extract('$WORK/fmus')"
    else
        "$PY" -c "import sys; sys.path.insert(0, 'tests/abi_suite'); import fmi3; fmi3.extract('$WORK/fmus3')"
    fi
done

VG=(valgrind -q --leak-check=full --errors-for-leak-kinds=definite,indirect
    --show-leak-kinds=definite,indirect --error-exitcode=99 --xml=yes)
status=0
results=()

if [ "$C_DRIVER" = 1 ] && [[ " ${VERSIONS[*]} " == *" 2 "* ]]; then
    gcc -O1 -g -Wall -Wextra -o "$WORK/driver" tests/abi_suite/memcheck_driver.c -ldl -lm
    for id in "${IDS[@]}"; do
        kind="$(fmu_kind "$id")"
        dir="$WORK/fmus/$id"
        guid="$("$PY" -c "import xml.etree.ElementTree as E; print(E.parse('$dir/modelDescription.xml').getroot().get('guid'))")"
        t0=$SECONDS
        set +e
        drv="$("${VG[@]}" --xml-file="$WORK/$id.xml" "$WORK/driver" "$dir/binaries/linux64/$id.so" \
            "$guid" "file://$dir/resources" "$kind" "$N" 2>"$WORK/$id.err")"
        rc=$?
        set -e
        vg="$("$PY" tests/abi_suite/vgparse.py "$WORK/$id.xml")"
        line="{\"run\": \"C driver $id\", \"cycles\": $N, \"rc\": $rc, \"seconds\": $((SECONDS - t0)), \"driver\": ${drv:-null}, \"valgrind\": $vg}"
        echo "$line"
        results+=("$line")
        if [ $rc -ne 0 ]; then status=1; tail -20 "$WORK/$id.err" >&2; fi
    done
fi

if [ "$C_DRIVER" = 1 ] && [[ " ${VERSIONS[*]} " == *" 3 "* ]]; then
    gcc -O1 -g -Wall -Wextra -o "$WORK/driver3" tests/abi_suite/memcheck_driver3.c -ldl -lm
    for id in "${IDS[@]}"; do
        kind="$(fmu_kind "$id")"
        dir="$WORK/fmus3/$id"
        read -r token time_vr guid2 < <("$PY" -c "
import sys; sys.path.insert(0, 'tests/abi_suite'); import fmi3
md = fmi3.read_description('$dir/modelDescription.xml')
print(md.token, md.by_name['time'].vr, fmi3.fmi2_guid('$id') or '')")
        t0=$SECONDS
        set +e
        drv="$("${VG[@]}" --xml-file="$WORK/fmi3-$id.xml" "$WORK/driver3" "$dir/binaries/x86_64-linux/$id.so" \
            "$token" "$dir/resources/" "$kind" "$N" "$time_vr" $guid2 2>"$WORK/fmi3-$id.err")"
        rc=$?
        set -e
        vg="$("$PY" tests/abi_suite/vgparse.py "$WORK/fmi3-$id.xml")"
        line="{\"run\": \"C driver FMI 3.0 $id\", \"cycles\": $N, \"rc\": $rc, \"seconds\": $((SECONDS - t0)), \"driver\": ${drv:-null}, \"valgrind\": $vg}"
        echo "$line"
        results+=("$line")
        if [ $rc -ne 0 ]; then status=1; tail -20 "$WORK/fmi3-$id.err" >&2; fi
    done
fi

# Model Exchange (the plant only: the controller and the wind are Co-Simulation only)
if [ "$ME_DRIVER" = 1 ] && [[ " ${IDS[*]} " == *" QuadrotorPlant "* ]]; then
    gcc -O1 -g -Wall -Wextra -o "$WORK/driver_me" tests/abi_suite/memcheck_driver_me.c -ldl -lm
    for v in "${VERSIONS[@]}"; do
        id=QuadrotorPlant
        if [ "$v" = 2 ]; then
            dir="$WORK/fmus/$id"; so="$dir/binaries/linux64/$id.so"; res="file://$dir/resources"
            key="$("$PY" -c "import xml.etree.ElementTree as E; print(E.parse('$dir/modelDescription.xml').getroot().get('guid'))")"
            run="ME driver $id"
        else
            dir="$WORK/fmus3/$id"; so="$dir/binaries/x86_64-linux/$id.so"; res="$dir/resources/"
            key="$("$PY" -c "import xml.etree.ElementTree as E; print(E.parse('$dir/modelDescription.xml').getroot().get('instantiationToken'))")"
            run="ME driver FMI 3.0 $id"
        fi
        t0=$SECONDS
        set +e
        drv="$("${VG[@]}" --xml-file="$WORK/me$v.xml" "$WORK/driver_me" "$v" "$so" "$key" "$res" \
            "$N" 2>"$WORK/me$v.err")"
        rc=$?
        set -e
        vg="$("$PY" tests/abi_suite/vgparse.py "$WORK/me$v.xml")"
        line="{\"run\": \"$run\", \"cycles\": $N, \"rc\": $rc, \"seconds\": $((SECONDS - t0)), \"driver\": ${drv:-null}, \"valgrind\": $vg}"
        echo "$line"
        results+=("$line")
        if [ $rc -ne 0 ]; then status=1; grep -v '^\[fmi-cs\]' "$WORK/me$v.err" | tail -20 >&2; fi
    done
fi

if [ "$PYTHON_CASES" = 1 ] && [[ " ${VERSIONS[*]} " == *" 2 "* ]]; then
    t0=$SECONDS
    set +e
    PYTHONMALLOC=malloc ABI_SUITE_FMUS="$WORK/fmus" "${VG[@]}" --error-exitcode=0 \
        --xml-file="$WORK/python.xml" "$PY" tests/abi_suite/runner.py --prefix-core \
        >"$WORK/python.out" 2>"$WORK/python.err"
    rc=$?
    set -e
    ncases=$(grep -c '^{' "$WORK/python.out" || true)
    nfail=$(grep -c '"ok": false' "$WORK/python.out" || true)
    vg="$("$PY" tests/abi_suite/vgparse.py "$WORK/python.xml" --only-obj Quadrotor)"
    line="{\"run\": \"python core cases\", \"cases\": $ncases, \"case_failures\": $nfail, \"rc\": $rc, \"seconds\": $((SECONDS - t0)), \"valgrind\": $vg}"
    echo "$line"
    results+=("$line")
    [ "$ncases" -gt 0 ] || status=1
fi

if [ "$PYTHON_CASES" = 1 ] && [[ " ${VERSIONS[*]} " == *" 3 "* ]]; then
    t0=$SECONDS
    set +e
    PYTHONMALLOC=malloc ABI_SUITE_FMUS3="$WORK/fmus3" "${VG[@]}" --error-exitcode=0 \
        --xml-file="$WORK/python3.xml" "$PY" tests/abi_suite/runner.py --fmi 3 --prefix-core \
        >"$WORK/python3.out" 2>"$WORK/python3.err"
    rc=$?
    set -e
    ncases=$(grep -c '^{' "$WORK/python3.out" || true)
    nfail=$(grep -c '"ok": false' "$WORK/python3.out" || true)
    vg="$("$PY" tests/abi_suite/vgparse.py "$WORK/python3.xml" --only-obj Quadrotor)"
    line="{\"run\": \"python FMI 3.0 core cases\", \"cases\": $ncases, \"case_failures\": $nfail, \"rc\": $rc, \"seconds\": $((SECONDS - t0)), \"valgrind\": $vg}"
    echo "$line"
    results+=("$line")
    [ "$ncases" -gt 0 ] || status=1
fi

# the verdict: invalid accesses and lost bytes must all be 0
"$PY" - "${results[@]}" <<'PY' || status=1
import json, sys
tot = {"invalid_accesses": 0, "definitely_lost_bytes": 0, "indirectly_lost_bytes": 0, "other_errors": 0}
bad = False
for r in map(json.loads, sys.argv[1:]):
    for k in tot:
        tot[k] += r["valgrind"][k]
    if r.get("driver") and r["driver"]["failures"]:
        bad = True
    for ex in r["valgrind"]["examples"]:
        print("  ", r["run"], ex["kind"], ex["what"], " <- ".join(ex["stack"][:5]), file=sys.stderr)
print(json.dumps({"memcheck_total": tot}))
sys.exit(1 if bad or any(tot.values()) else 0)
PY
exit $status
