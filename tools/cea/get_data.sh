#!/usr/bin/env bash
# Fetch NASA's thermo.inp, trans.inp and licence from the `cea` 3.3.4 source distribution on PyPI
# (through pip, the registry's ordinary client), check the archive's sha256 and extract the three
# files into data/ (thermo.inp, trans.inp, LICENSE-NASA-CEA.txt). The committed files are exactly
# what this script extracts; see data/README.md.
#
# Usage: bash tools/cea/get_data.sh [DATA_DIR]     (default: data/ of this repository)
set -euo pipefail

VERSION=3.3.4
SHA256=6e744f3eb82b56f6034c2a571c0f5ec886622ebff3d8bad630ad0fd523be057f

here=$(cd "$(dirname "$0")" && pwd)
data=${1:-$here/../../data}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# --no-binary cea: the source archive (it holds data/); build dependencies may still be wheels.
pip download --quiet --no-deps --no-binary cea "cea==$VERSION" -d "$tmp" >&2
sdist="$tmp/cea-$VERSION.tar.gz"
[ -f "$sdist" ] || { echo "get_data.sh: pip did not save $sdist" >&2; exit 1; }
got=$(sha256sum "$sdist" | cut -d' ' -f1)
echo "cea-$VERSION.tar.gz sha256 $got"
if [ "$got" != "$SHA256" ]; then
    echo "get_data.sh: sha256 mismatch (expected $SHA256)" >&2
    exit 1
fi
tar -xzf "$sdist" -C "$tmp" "cea-$VERSION/data/thermo.inp" "cea-$VERSION/data/trans.inp" \
    "cea-$VERSION/LICENSE.txt"
mkdir -p "$data"
cp "$tmp/cea-$VERSION/data/thermo.inp" "$data/thermo.inp"
cp "$tmp/cea-$VERSION/data/trans.inp" "$data/trans.inp"
cp "$tmp/cea-$VERSION/LICENSE.txt" "$data/LICENSE-NASA-CEA.txt"
( cd "$data" && sha256sum thermo.inp trans.inp LICENSE-NASA-CEA.txt )
