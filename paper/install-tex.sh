#!/bin/sh
# Install the TeX Live subset that builds paper/report.tex (latexmk + pdflatex),
# plus poppler-utils for pdftotext in the report test. Debian 12; idempotent.
set -eu

PACKAGES="texlive-latex-base texlive-latex-recommended texlive-fonts-recommended latexmk poppler-utils"

missing=""
for pkg in $PACKAGES; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
        missing="$missing $pkg"
    fi
done
if [ -z "$missing" ]; then
    echo "TeX packages already installed:$(printf ' %s' $PACKAGES)"
    exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
    SUDO="sudo"
fi
$SUDO apt-get update
# shellcheck disable=SC2086
$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $PACKAGES
