#!/usr/bin/env bash
# Builds the documentation site into target/doc-site/ (open target/doc-site/index.html) with Sphinx and
# MyST (pinned in tests/python/requirements.txt): README.md as the front page, every docs/*.md, and the
# Python API reference generated from the installed module's docstrings. Warnings are errors: a link to a
# missing page, file or heading anchor fails the build, as does a docstring Sphinx cannot read.
# Usage: bash docs/site/build.sh [PYTHON]   (default target/py-test-venv/bin/python, left by
# tests/python/suite.sh with the module and the pinned tools installed)
set -euo pipefail
cd "$(dirname "$0")/../.."
py="${1:-target/py-test-venv/bin/python}"
src=target/doc-site-src
out=target/doc-site
rm -rf "$src" "$out"
mkdir -p "$src/docs"
# The pages keep the repository's layout, so that their links (README.md -> docs/GUIDE.md, GUIDE.md ->
# MODEL.md) are the same on the site as on a forge.
cp README.md "$src/index.md"
cp docs/*.md "$src/docs/"
cp docs/site/api.md "$src/api.md"
{
    echo
    echo '```{toctree}'
    echo ':hidden:'
    echo
    for f in docs/GUIDE.md docs/MODEL.md docs/REPRODUCTION.md docs/VALIDATION.md docs/BEYOND.md \
        docs/PERFORMANCE.md docs/ARCHITECTURE.md; do
        echo "${f%.md}"
    done
    echo api
    echo '```'
} >> "$src/index.md"
missing=$(comm -23 <(ls docs/*.md | sort) <(grep -o 'docs/[A-Z_]*\.md' docs/site/build.sh | sort -u))
if [ -n "$missing" ]; then
    echo "error: docs/site/build.sh does not put these pages on the site: $missing" >&2
    exit 1
fi
"$py" -m sphinx -b html -W --keep-going -q -c docs/site "$src" "$out"
echo "== documentation site written to $out/index.html"
