#!/bin/bash
# The engine calls no libm function whose bits depend on the CPU or the glibc release (core/PortableMath.h):
# of the symbols libsgf_core imports, those that libm or libmvec export must be in ALLOWED, the functions
# IEEE 754 rounds exactly (or that only move bits), and none may be a GSL distribution (they call libm
# inside GSL). Usage: core_imports_test.sh LIBSGF_CORE.
set -euo pipefail
lib=$1
ALLOWED="ceil copysign fabs floor fma fmax fmin fmod frexp ldexp llrint llround lrint lround modf nearbyint
nextafter rint round scalbn sqrt trunc"
command -v nm >/dev/null || { echo "SKIP: nm (binutils) not found"; exit 77; }
exports=$(mktemp)
trap 'rm -f "$exports"' EXIT
found=0
for name in libm.so.6 libmvec.so.1; do
  path=$(gcc -print-file-name="$name" 2>/dev/null || true)
  [ -e "$path" ] || path=$(ldconfig -p 2>/dev/null | awk -v n="$name" '$1 == n {print $NF; exit}')
  [ -n "$path" ] && [ -e "$path" ] || continue
  nm -D --defined-only "$path" | awk '{print $NF}' | sed 's/@.*//' >> "$exports"
  found=1
done
[ "$found" = 1 ] || { echo "SKIP: libm.so.6 not found"; exit 77; }
imports=$(nm -u "$lib" | awk '{print $NF}' | sed 's/@.*//' | sort -u)
bad=$(comm -12 <(sort -u "$exports") <(echo "$imports") | grep -vxF -f <(tr ' ' '\n' <<<"$ALLOWED" | grep .) || true)
gsl=$(grep -E '^gsl_(ran|sf|cdf)_' <<<"$imports" || true)
if [ -n "$bad$gsl" ]; then
  echo "FAIL: $lib imports CPU- or release-dependent math: $(echo $bad $gsl)"
  echo "Call core/PortableMath.h (and RandomStream::standardNormal) instead."
  exit 1
fi
echo "OK: of libm, $lib imports only: $(comm -12 <(sort -u "$exports") <(echo "$imports") | tr '\n' ' ')"
