"""Contact history kept only for the contacts that touch: a pool of history rows with a stack of free rows.

A contact (a neighbour-list pair, or a particle and a wall) holds a pool row while its surfaces touched at the last
force computation, and none (slot −1) otherwise; a contact that opens gives its row back, zeroed. So a new contact
finds a zero history, as a dense array of one row per list pair with a "touching" flag would give it, and the
forces are those of such an array bit for bit, at a fraction of its memory: in a settled cone about a quarter of the
list pairs touch (docs/reference.md §10.6). This is how LAMMPS keeps its histories too (fix neighbor/history stores
the partners and values of touching pairs only).

A pool is (hist, free, nfree): hist (capacity, width) float64 rows, zero while free; free (capacity,) int32 whose
first nfree entries are the free rows (a stack: the last is taken first); nfree lives in a counter slot of the
caller. A full pool grows by POOL_GROWTH in integrate.compute_forces, between particles, outside the contact
loops (the only time two copies are alive).

Row widths: the tangential displacement (3 slots), and with rolling resistance the rolling displacement (3 more).
"""
from __future__ import annotations

import numba as nb
import numpy as np

#: slots of a history row: tangential displacement 0-2, rolling displacement 3-5 (only with rolling resistance)
SLIDING_WIDTH = 3
ROLLING_WIDTH = 6
#: a pool's first capacity (rows), and the factor by which a full pool grows
POOL_START = 256
POOL_GROWTH = 1.5
#: a contact without a history row
NO_ROW = -1


def row_width(rolling: bool) -> int:
    """Slots per history row: ROLLING_WIDTH with rolling resistance, else SLIDING_WIDTH."""
    return ROLLING_WIDTH if rolling else SLIDING_WIDTH


def empty_pool(width: int, capacity: int = POOL_START) -> tuple[np.ndarray, np.ndarray]:
    """(hist, free) of a pool with every row free (nfree = capacity); rows are taken from 0 up."""
    return np.zeros((capacity, width)), np.arange(capacity - 1, -1, -1, dtype=np.int32)


@nb.njit(cache=True)
def grow(hist, free, nfree):
    """A pool POOL_GROWTH times larger (at least one row more) with the same rows in use: (hist, free, nfree)."""
    cap = hist.shape[0]
    new_cap = max(cap + 1, int(cap * POOL_GROWTH))
    new_hist = np.zeros((new_cap, hist.shape[1]))
    new_hist[:cap] = hist
    new_free = np.empty(new_cap, np.int32)
    new_free[:nfree] = free[:nfree]
    added = new_cap - cap
    for r in range(added):  # the new rows, lowest on top of the stack
        new_free[nfree + r] = new_cap - 1 - r
    return new_hist, new_free, nfree + added


@nb.njit(cache=True, inline="always")
def release(hist, free, nfree, row):
    """Give a row back (zeroed); returns the new nfree."""
    for c in range(hist.shape[1]):
        hist[row, c] = 0.0
    free[nfree] = row
    return nfree + 1


@nb.njit(cache=True)
def carry_rows(old_start, old_j, old_slot, new_start, new_j, fresh, hist, free):
    """The row of every pair of the new list: the history the same pair had in the old list, none for new pairs and
    for pairs with a particle (re)inserted since the old list was built (fresh[i] = 1); rows of old pairs not
    carried (a fresh or removed particle's) are zeroed. The rows are then renumbered in the order of the new list
    (the force loop reads them nearly in sequence) and the free stack is rebuilt from scratch to hand out the rest
    in ascending order (so the old stack is not read). Returns (new_slot, nfree)."""
    n = new_start.shape[0] - 1
    new_slot = np.full(new_j.shape[0], NO_ROW, np.int32)
    carried = np.zeros(hist.shape[0], np.int8)
    for i in range(n):
        if fresh[i]:
            continue
        o0 = old_start[i]
        o1 = old_start[i + 1]
        for k in range(new_start[i], new_start[i + 1]):
            j = new_j[k]
            if fresh[j]:
                continue
            for q in range(o0, o1):
                if old_j[q] == j:
                    row = old_slot[q]
                    if row != NO_ROW:
                        new_slot[k] = row
                        carried[row] = 1
                    break
    width = hist.shape[1]
    for q in range(old_slot.shape[0]):
        row = old_slot[q]
        if row != NO_ROW and carried[row] == 0:
            for c in range(width):
                hist[row, c] = 0.0
    return new_slot, _renumber(new_slot, hist, free, carried)


@nb.njit(cache=True)
def _renumber(slots, hist, free, held):
    """Move the rows held by `slots` to 0, 1, ... in the order of `slots` (in place, following the cycles of the
    permutation; held[row] = 1 marks the rows in use and is used up), the free (zero) rows above them. Returns
    nfree."""
    cap = hist.shape[0]
    dest = np.empty(cap, np.int32)
    top = 0
    for k in range(slots.shape[0]):
        if slots[k] != NO_ROW:
            dest[slots[k]] = top
            slots[k] = top
            top += 1
    spare = top
    for row in range(cap):
        if held[row] == 0:
            dest[row] = spare
            spare += 1
    width = hist.shape[1]
    tmp = np.empty(width)
    done = held  # reused as the mark of the rows already moved
    for row in range(cap):
        done[row] = 0
    for start in range(cap):
        if done[start] or dest[start] == start:
            continue
        for c in range(width):
            tmp[c] = hist[start, c]
        row = start
        while True:  # the row at `row` goes to dest[row], whose content moves on
            to = dest[row]
            done[row] = 1
            if to == start:
                for c in range(width):
                    hist[to, c] = tmp[c]
                break
            for c in range(width):
                t = hist[to, c]
                hist[to, c] = tmp[c]
                tmp[c] = t
            row = to
    nfree = cap - top
    for r in range(nfree):  # lowest free row on top of the stack
        free[r] = cap - 1 - r
    return nfree


@nb.njit(cache=True)
def release_all(slots, hist, free, nfree):
    """Release the rows of every contact in the 1-D array `slots` (set to NO_ROW in place); returns nfree."""
    for k in range(slots.shape[0]):
        if slots[k] != NO_ROW:
            nfree = release(hist, free, nfree, slots[k])
            slots[k] = NO_ROW
    return nfree


def pool_is_consistent(slots: np.ndarray, hist: np.ndarray, free: np.ndarray, nfree: int) -> bool:
    """Every row either held by exactly one contact or on the free stack (once), free rows zero, slots in range:
    what the kernels assume without checking (for checkpoints read from disk)."""
    cap = hist.shape[0]
    if free.shape != (cap,) or not 0 <= nfree <= cap:
        return False
    held = slots[slots != NO_ROW].ravel()
    stack = free[:nfree]
    if np.any((slots < NO_ROW) | (slots >= cap)) or held.size + nfree != cap:
        return False
    rows = np.concatenate([held, stack]).astype(np.int64)
    if np.any(rows < 0) or np.any(rows >= cap) or not np.array_equal(np.sort(rows), np.arange(cap)):
        return False
    return not np.any(hist[stack])
