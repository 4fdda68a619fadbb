"""Small real tmpfs disks for the fault-injection tests (root only): mount, fill, unmount."""
import contextlib
import os
import subprocess

import pytest


def require_root():
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root (the test command runs as root)")


@contextlib.contextmanager
def small_disk(parent, kib):
    """A tmpfs of `kib` KiB mounted under parent/disk, unmounted (lazily if busy) afterwards."""
    require_root()
    mnt = os.path.join(str(parent), "disk")
    os.makedirs(mnt, exist_ok=True)
    subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={kib}k", "tmpfs", mnt], check=True)
    try:
        yield mnt
    finally:
        if subprocess.run(["umount", mnt], capture_output=True).returncode != 0:
            subprocess.run(["umount", "-l", mnt], check=True)


def fill(mnt, leave_bytes):
    """Writes a ballast file so that about leave_bytes stay free."""
    st = os.statvfs(mnt)
    free = st.f_bavail * st.f_frsize
    with open(os.path.join(mnt, "ballast"), "wb") as f:
        f.write(b"\0" * max(0, free - leave_bytes))


def resize(mnt, kib):
    subprocess.run(["mount", "-o", f"remount,size={kib}k", mnt], check=True)


def temp_files(folder, skip=()):
    """Every file or folder under `folder` whose name marks it temporary."""
    found = []
    for dirpath, dirnames, filenames in os.walk(folder):
        dirnames[:] = [d for d in dirnames if os.path.join(dirpath, d) not in skip]
        found += [os.path.join(dirpath, n) for n in filenames + dirnames
                  if ".tmp" in n or "in-memory" in n]
    return found


def assert_failed_cleanly(proc, mnt, skip=()):
    """Exit 1 (no signal), the cause named, no temporary file left."""
    assert proc.returncode == 1, (proc.returncode, proc.stderr[-2000:])
    assert "No space left on device" in proc.stderr, proc.stderr[-2000:]
    assert temp_files(mnt, skip) == []
