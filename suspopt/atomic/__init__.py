"""Output transactions: every file a command writes is complete or absent, and a run's
outputs appear together or not at all.

A command lists its outputs in an :class:`OutputSet` *before* the work (every target is
checked then), writes them inside :meth:`OutputSet.transaction`, and the set moves them
into place only when all were written::

    outs = OutputSet(inputs=[study_file])
    csv = outs.add(args.csv, key="csv")           # checked now: InputError if unusable
    ...solve...
    with outs.transaction() as tx:
        tx.write_text(csv, table)
        with tx.open(plot, "wb") as f:            # or tx.temp_path(plot) for a file name
            fig.savefig(f, format="png")
    # here every output is in place; on any exception none appeared or changed

Rules, and why:

- A target must not be an input of the run (same path or same file), nor another output
  of the run (after resolving symlinks), nor a folder.
- Devices, FIFOs and sockets are refused rather than written into: writing into one
  cannot be staged and undone, so "all or nothing" would not hold (and a FIFO without a
  reader blocks); replacing one (as a rename would, run as root) destroys it.
- A symlinked target is written *through*: its target gets the new content and the link
  stays a link, as shell redirection does; the temporary goes beside the link's target
  so the final rename stays within one file system.
- The folder must exist (or be one this set creates, :meth:`OutputSet.add_folder`) and
  must really accept a new file: a probe file is created and removed at once, which also
  catches read-only mounts and root on /proc, where permission bits say nothing.
- Temporaries have short fixed-length names (``.suspopt-`` and 8 random letters), so any final name
  within the file system's limit works; a final name over the limit is refused.
- Commit: an existing target is hard-linked to a backup, then every temporary is renamed
  over its target; a rename failing part-way puts the backups back.
- A folder declared ``whole`` (a run's result folder) is committed in one step instead:
  its new content is written in a sibling folder (with the files this run does not write
  carried over as hard links) and swapped in by ``renameat2(RENAME_EXCHANGE)``, or, where
  that is missing, by two renames under a journal; :func:`recover` (run whenever the
  folder is declared again) completes a swap that was done and rolls back one that was
  not, so a killed run leaves the old folder or the new one, never a mix. SIGINT and SIGTERM
  wait until the renames are done; before that SIGTERM unwinds like an exception, so the
  temporaries (and folders this set created) are removed.

Errors: an unusable target is an :class:`~suspopt.errors.InputError` (exit 2, found before
any work); a write failing later (disk full, file system gone read-only) is an
:class:`OutputError`, also an ``InputError`` so the command prints one line and exits 2:
nothing was written and the remedy is the user's (free space, another place).
"""

from .base import TEMP_PREFIX, OutputError, Terminated
from .outputs import OutputSet, atomic_path, write_file, write_text
from .swap import recover

__all__ = ["TEMP_PREFIX", "OutputError", "Terminated", "OutputSet", "atomic_path",
           "write_file", "write_text", "recover"]
