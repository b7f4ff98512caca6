#!/usr/bin/python3
"""Installs exactly the packages of an npm lockfile (v2/v3) into its node_modules.

    tools/npm_lock_install.py tools            # reads tools/package-lock.json

The tests need a few npm packages (the Khronos glTF-Validator); Debian's `npm` package brings
349 Debian packages with it (2-3 minutes of dpkg on a fresh machine, a sixth of the
test command's budget), while Node itself brings 13. This does what `npm ci` does for a lockfile
without install scripts: each tarball from the registry, checked against the lockfile's
integrity hash before anything is written, unpacked into a temporary folder and moved into
place. A package already present at the locked version is left alone; nothing is left half
written if a download or a check fails. Update the lockfile with npm as usual
(`npm install --package-lock-only`); `npm_config_registry` selects another registry.
"""
import base64
import hashlib
import io
import json
import os
import pathlib
import shutil
import sys
import tarfile
import tempfile
import urllib.request


def tarball_url(registry, name, entry):
    if entry.get("resolved"):
        return entry["resolved"]
    base = name.rsplit("/", 1)[-1]
    return f"{registry}/{name}/-/{base}-{entry['version']}.tgz"


def check_integrity(data, integrity, name):
    for token in integrity.split():
        algo, _, digest = token.partition("-")
        if algo in ("sha512", "sha384", "sha256", "sha1"):
            actual = base64.b64encode(hashlib.new(algo, data).digest()).decode()
            if actual != digest:
                raise SystemExit(f"npm_lock_install: {name}: {algo} of the download does not match the lockfile")
            return
    raise SystemExit(f"npm_lock_install: {name}: no usable integrity hash in the lockfile")


def unpack(data, target):
    """Unpacks an npm tarball (every member under one top folder, usually package/) into target."""
    with tarfile.open(fileobj=io.BytesIO(data), mode="r:gz") as tar:
        for member in tar.getmembers():
            parts = pathlib.PurePosixPath(member.name).parts[1:]
            if not parts or ".." in parts or member.name.startswith("/"):
                continue
            if not (member.isfile() or member.isdir()):
                continue  # npm packages carry no links we need; never follow one out of target
            out = target.joinpath(*parts)
            if member.isdir():
                out.mkdir(parents=True, exist_ok=True)
                continue
            out.parent.mkdir(parents=True, exist_ok=True)
            with tar.extractfile(member) as src, open(out, "wb") as dst:
                shutil.copyfileobj(src, dst)
            os.chmod(out, 0o755 if member.mode & 0o111 else 0o644)


def main():
    if len(sys.argv) != 2:
        raise SystemExit("usage: npm_lock_install.py DIR   (DIR holds package-lock.json)")
    root = pathlib.Path(sys.argv[1]).resolve()
    lock_path = root / "package-lock.json"
    try:
        lock = json.loads(lock_path.read_text())
    except (OSError, ValueError) as e:
        raise SystemExit(f"npm_lock_install: cannot read {lock_path}: {e}")
    packages = lock.get("packages")
    if lock.get("lockfileVersion", 0) < 2 or not isinstance(packages, dict):
        raise SystemExit(f"npm_lock_install: {lock_path} is not an npm lockfile v2 or v3")
    registry = os.environ.get("npm_config_registry", "https://registry.npmjs.org").rstrip("/")
    for path, entry in sorted(packages.items()):
        if not path.startswith("node_modules/") or entry.get("link") or entry.get("dev"):
            continue
        name = path.rsplit("node_modules/", 1)[1]
        if entry.get("hasInstallScript"):
            raise SystemExit(f"npm_lock_install: {name} has an install script; use npm for it")
        target = root / path
        manifest = target / "package.json"
        if manifest.is_file():
            try:
                if json.loads(manifest.read_text()).get("version") == entry["version"]:
                    continue
            except ValueError:
                pass
        url = tarball_url(registry, name, entry)
        try:
            with urllib.request.urlopen(url, timeout=60) as response:
                data = response.read()
        except OSError as e:
            raise SystemExit(f"npm_lock_install: cannot download {url}: {e}")
        check_integrity(data, entry.get("integrity", ""), name)
        target.parent.mkdir(parents=True, exist_ok=True)
        staging = pathlib.Path(tempfile.mkdtemp(prefix=".npm-", dir=target.parent))
        try:
            unpack(data, staging)
            if target.exists():
                shutil.rmtree(target)
            staging.rename(target)
        finally:
            shutil.rmtree(staging, ignore_errors=True)
        print(f"npm_lock_install: {name}@{entry['version']}")


if __name__ == "__main__":
    main()
