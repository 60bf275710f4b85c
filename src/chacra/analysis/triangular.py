"""Batched linear solves with the constraint Jacobian at every step of a motion.

The Jacobians of chacra's mechanisms are block triangular: a crank, a geared
body or a dyad adds equations that involve its own bodies and bodies placed
before it. Ordered so (the block triangular form: a matching of equations to
variables, then the strongly connected components of the dependencies in
topological order), a solve is a forward or a backward substitution through
blocks of 3 or 6 unknowns, each solved for all steps at once (one batched
LAPACK call per block). A mechanism
with redundant constraints (more equations than unknowns) or that is
structurally singular falls back to a dense least-norm solve per step.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse.csgraph import connected_components, maximum_bipartite_matching

__all__ = ["BatchedJacobian"]

#: columns up to which a block's coupling to the later blocks is one matrix product over all its entries;
#: beyond, entry by entry over the columns each entry's row is nonzero for (a 100-part chain: 4x faster)
_FEW_COLUMNS = 64


@dataclass(frozen=True, eq=False)
class _Block:
    rows: np.ndarray  # (d,) equations
    columns: np.ndarray  # (d,) variables
    diagonal: np.ndarray  # (E,) entries inside the block
    diagonal_scatter: np.ndarray  # (E, d * d) 0/1: their place in the flattened block
    row_entries: np.ndarray  # entries in the block's rows, outside its columns (forward solve)
    row_scatter: np.ndarray  # (d, E) 0/1: the local row of each
    column_entries: np.ndarray  # entries in the block's columns, outside its rows (transposed solve)
    column_scatter: np.ndarray  # (d, E) 0/1: the local column of each
    # the column entries in rounds, each (entries, their local columns) with no local column twice: round j
    # holds the j-th entry of each local column, so that the rounds in turn subtract as the entries one by one
    column_rounds: tuple


class BatchedJacobian:
    """The Jacobian (m, n) at S steps, given as COO entries with values (S, nnz).

    Parameters
    ----------
    rows, columns : ndarray of int, shape (nnz,)
        The structure (duplicates are summed).
    values : ndarray, shape (S, nnz)
    shape : tuple of int
        (m, n).
    """

    def __init__(self, rows: np.ndarray, columns: np.ndarray, values: np.ndarray, shape: tuple[int, int],
                 blocks: list[_Block] | None | bool = True) -> None:
        self.rows, self.columns, self.values = rows, columns, values
        self.shape = shape
        self.steps = values.shape[0]
        self.blocks = _block_triangular(rows, columns, shape) if blocks is True else blocks
        if self.blocks is None:
            self._dense_pinv = np.linalg.pinv(self.dense())
            self._diagonal = self._inverses = None
        else:
            self._dense_pinv = None
            self._inverses = None
            self._diagonal = [(values[:, block.diagonal] @ block.diagonal_scatter).reshape(self.steps, len(block.rows),
                                                                                            len(block.rows))
                              for block in self.blocks]

    def factorize(self) -> BatchedJacobian:
        """Invert the diagonal blocks once (blocks of one size in one call), for matrices solved with many times.

        Returns the matrix itself; its solves then multiply by the inverses.
        """
        if self._diagonal is None or self._inverses is not None:
            return self
        inverses: list = [None] * len(self.blocks)
        sizes: dict[int, list[int]] = {}
        for k, block in enumerate(self.blocks):
            sizes.setdefault(len(block.rows), []).append(k)
        for d, members in sizes.items():
            stacked = np.stack([self._diagonal[k] for k in members], axis=1).reshape(-1, d, d)
            try:
                inverted = np.linalg.inv(stacked)
            except np.linalg.LinAlgError:  # a singular configuration at some step
                inverted = np.linalg.pinv(stacked)
            inverted = inverted.reshape(self.steps, len(members), d, d)
            for position, k in enumerate(members):
                inverses[k] = np.ascontiguousarray(inverted[:, position])
        self._inverses = inverses
        return self

    def with_values(self, values: np.ndarray) -> BatchedJacobian:
        """A matrix of the same structure with other values (S, nnz), keeping the ordering."""
        return BatchedJacobian(self.rows, self.columns, values, self.shape, self.blocks)

    def at_steps(self, steps: np.ndarray) -> BatchedJacobian:
        """The same Jacobian at a subset of its steps (indices (S',)), reusing the structure."""
        subset = object.__new__(BatchedJacobian)
        subset.rows, subset.columns, subset.values = self.rows, self.columns, self.values[steps]
        subset.shape, subset.steps, subset.blocks = self.shape, len(steps), self.blocks
        subset._dense_pinv = None if self._dense_pinv is None else self._dense_pinv[steps]
        subset._diagonal = None if self._diagonal is None else [block[steps] for block in self._diagonal]
        subset._inverses = None if self._inverses is None else [block[steps] for block in self._inverses]
        return subset

    def dense(self) -> np.ndarray:
        """The Jacobian of every step, shape (S, m, n)."""
        m, n = self.shape
        matrix = np.zeros((self.steps, m * n))
        np.add.at(matrix.T, self.rows * n + self.columns, self.values.T)
        return matrix.reshape(self.steps, m, n)

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``x`` with ``J x = rhs`` at every step; rhs (S, m) or (S, m, R)."""
        single = rhs.ndim == 2
        rhs = rhs[..., None] if single else rhs
        if self.blocks is None:
            result = np.matmul(self._dense_pinv, rhs)
        else:
            result = np.zeros((self.steps, self.shape[1], rhs.shape[2]))
            for k, block in enumerate(self.blocks):
                local = rhs[:, block.rows, :]
                if len(block.row_entries):
                    known = self.values[:, block.row_entries, None] * result[:, self.columns[block.row_entries], :]
                    local = local - np.matmul(block.row_scatter, known)
                if self._inverses is not None:
                    result[:, block.columns, :] = np.matmul(self._inverses[k], local)
                else:
                    result[:, block.columns, :] = _solve(self._diagonal[k], local)
        return result[..., 0] if single else result

    def inverse_columns(self, rows: np.ndarray, variables_first: bool = False) -> np.ndarray:
        """The columns ``rows`` (R,) of ``J^-1`` at every step, shape (S, n, R), or (n, S, R) with
        ``variables_first``.

        Column r is nonzero only from the block of equation r on: with the columns
        sorted by their block, block k of the forward solve works on the columns
        of the blocks up to k only (half the work of a full solve for a chain).
        """
        rows = np.asarray(rows, dtype=int)
        if self.blocks is None:
            columns = self._dense_pinv[:, :, rows]
            return columns.transpose(1, 0, 2).copy() if variables_first else columns
        position = np.empty(self.shape[0], dtype=int)
        for k, block in enumerate(self.blocks):
            position[block.rows] = k
        order = np.argsort(position[rows], kind="stable")
        ordered = rows[order]
        ends = np.searchsorted(position[ordered], np.arange(len(self.blocks)), side="right")
        # variables first, (n, S, R): a block's rows and the entries it reads are then whole slabs, and the
        # coupling to earlier blocks is one matrix product for all steps
        result = np.zeros((self.shape[1], self.steps, len(rows)))
        values = self.values.T  # (nnz, S)
        for k, block in enumerate(self.blocks):
            count = int(ends[k])
            if count == 0:
                continue
            d = len(block.rows)
            local = np.zeros((d, self.steps, count))
            own = np.flatnonzero(position[ordered[:count]] == k)
            local_row = {int(row): i for i, row in enumerate(block.rows)}
            local[[local_row[int(r)] for r in ordered[own]], :, own] = 1.0
            if len(block.row_entries):
                known = values[block.row_entries][:, :, None] * result[self.columns[block.row_entries], :, :count]
                local -= (block.row_scatter @ known.reshape(len(block.row_entries), -1)).reshape(d, self.steps, count)
            local = local.transpose(1, 0, 2)  # (S, d, count)
            if self._inverses is not None:
                solved = np.matmul(self._inverses[k], local)
            else:
                solved = _solve(self._diagonal[k], local)
            result[block.columns, :, :count] = solved.transpose(1, 0, 2)
        # back to the order asked for: a gather along the last axis (np.take), several times faster than a
        # scatter into it
        inverse = np.argsort(order, kind="stable")
        if variables_first:
            return np.take(result, inverse, axis=2)
        return np.take(result.transpose(1, 0, 2), inverse, axis=2)

    def inverse_rows(self, columns: np.ndarray) -> np.ndarray:
        """The rows ``columns`` (R,) of ``J^-1`` at every step, as (m, S, R): ``[r, s, q] = J^-1[columns[q], r]``.

        Solved as ``J^T y = e_c``; in the backward substitution the solution for a
        variable of block k is nonzero only in blocks up to k, so with the columns
        sorted by their block (last first) each block works on the columns of the
        blocks after it only.
        """
        result, places = self.inverse_rows_unordered(columns)
        return np.take(result, places, axis=2)  # back to the order asked for

    def inverse_rows_unordered(self, columns: np.ndarray, like: np.ndarray | None = None
                               ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`inverse_rows` as it is solved, the columns in the order of their blocks, and where each is:
        ``result[:, :, places[q]]`` is the row ``columns[q]`` of ``J^-1`` (saves putting a large result in order
        for a caller that reads it by column).

        ``like`` (R',), columns that include ``columns``: each block couples its rows as it would solving for
        those (matrix product or entry by entry, :data:`_FEW_COLUMNS`), so that a few columns come out as in
        the solve of them all (the same operations on the same numbers).
        """
        columns = np.asarray(columns, dtype=int)
        if self.blocks is None:
            return self._dense_pinv[:, columns, :].transpose(2, 0, 1).copy(), np.arange(len(columns))
        order, ordered, block_of, counts = self._backward_order(columns)
        result = np.zeros((self.shape[0], self.steps, len(columns)))
        paths = None if like is None else self._backward_order(np.asarray(like, dtype=int))[3]
        for block, count, solved in self._backward(ordered, block_of, counts, result, paths):
            result[block.rows, :, :count] = solved.transpose(1, 0, 2)
        return result, np.argsort(order, kind="stable")

    def inverse_rows_blocks(self, columns: np.ndarray):
        """The rows of :meth:`inverse_rows_unordered` block by block as they are solved, without keeping them.

        Returns
        -------
        places : ndarray of int, shape (R,)
            As :meth:`inverse_rows_unordered` gives.
        blocks : iterator of (rows, solved)
            For each block (last first), its equations ``rows`` (d,) and ``solved`` (S, d, count): their
            entries in the first ``count`` columns as sorted (the others are 0). A row is held only until no
            block still to be solved reads it: a long chain's rows never all at once.
        """
        columns = np.asarray(columns, dtype=int)
        if self.blocks is None:
            raise ValueError("a matrix without a block triangular form is solved whole")
        order, ordered, block_of, counts = self._backward_order(columns)
        solved_blocks = ((block.rows, solved) for block, _, solved in self._backward(ordered, block_of, counts))
        return np.argsort(order, kind="stable"), solved_blocks

    def _backward_order(self, columns: np.ndarray):
        """The columns sorted by their block, last first: the order (R,), the sorted columns, their blocks,
        and for each block how many of the sorted columns its rows can be nonzero in (a prefix)."""
        position = np.empty(self.shape[1], dtype=int)
        for k, block in enumerate(self.blocks):
            position[block.columns] = k
        order = np.argsort(-position[columns], kind="stable")
        ordered = columns[order]
        block_of = position[ordered]
        counts = np.searchsorted(-block_of, -np.arange(len(self.blocks)), side="right")
        return order, ordered, block_of, counts

    def _backward(self, ordered, block_of, counts, result: np.ndarray | None = None, paths=None):
        """The backward substitution of ``J^T y = e_c`` for the sorted columns: yields (block, count, solved
        (S, d, count)) for each block, last first.

        The rows solved are read from ``result`` (m, S, R), which the caller fills with each block's rows
        before the next is solved, or without it, from rows held here while a block still to be solved reads
        them. ``paths`` (blocks,): the counts that choose how each block is coupled (default ``counts``).
        """
        paths = counts if paths is None else paths
        values = self.values.T  # (nnz, S)
        row_count = np.zeros(self.shape[0], dtype=int)
        held: dict[int, np.ndarray] = {}
        if result is None:
            last_reader = np.full(self.shape[0], -1)  # the last block solved (the first in order) reading a row
            for k in range(len(self.blocks) - 1, -1, -1):
                last_reader[self.rows[self.blocks[k].column_entries]] = k
        for k in range(len(self.blocks) - 1, -1, -1):
            block = self.blocks[k]
            count = int(counts[k])
            if count == 0:
                continue
            d = len(block.rows)
            local = np.zeros((d, self.steps, count))
            own = np.flatnonzero(block_of[:count] == k)
            local_column = {int(column): i for i, column in enumerate(block.columns)}
            local[[local_column[int(c)] for c in ordered[own]], :, own] = 1.0
            if len(block.column_entries) and paths[k] <= _FEW_COLUMNS:
                rows = self.rows[block.column_entries]
                solved_rows = (result[rows, :, :count] if result is not None
                               else _gathered(held, row_count, rows, self.steps, count))
                known = values[block.column_entries][:, :, None] * solved_rows
                local -= (block.column_scatter @ known.reshape(len(block.column_entries), -1)).reshape(
                    d, self.steps, count)
            elif len(block.column_entries):
                # each entry subtracts its value times the solved row it reads, over the columns that row is
                # nonzero for (a later block's, often far fewer than this block's: a chain's far end)
                # (the entries of one round at once: beyond its row's width a row is 0, and subtracting 0 changes
                # no number)
                for entries, targets in block.column_rounds:
                    rows = self.rows[entries]
                    width = min(int(row_count[rows].max()), count)
                    if width:
                        solved_rows = (result[rows, :, :width] if result is not None
                                       else _gathered(held, row_count, rows, self.steps, width))
                        local[targets, :, :width] -= values[entries][:, :, None] * solved_rows
            local = local.transpose(1, 0, 2)  # (S, d, count)
            if self._inverses is not None:
                solved = np.matmul(self._inverses[k].transpose(0, 2, 1), local)
            else:
                solved = _solve(self._diagonal[k].transpose(0, 2, 1), local)
            yield block, count, solved
            row_count[block.rows] = count
            if result is None:
                for i, row in enumerate(block.rows.tolist()):
                    if last_reader[row] >= 0:
                        held[row] = np.ascontiguousarray(solved[:, i, :])
                for row in [r for r in held if last_reader[r] >= k]:  # read by no block still to be solved
                    del held[row]

    def solve_transposed(self, rhs: np.ndarray) -> np.ndarray:
        """``y`` with ``J^T y = rhs`` at every step; rhs (S, n) or (S, n, R)."""
        single = rhs.ndim == 2
        rhs = rhs[..., None] if single else rhs
        if self.blocks is None:
            result = np.matmul(self._dense_pinv.transpose(0, 2, 1), rhs)
        else:
            result = np.zeros((self.steps, self.shape[0], rhs.shape[2]))
            for k in range(len(self.blocks) - 1, -1, -1):
                block = self.blocks[k]
                local = rhs[:, block.columns, :]
                if len(block.column_entries):
                    known = self.values[:, block.column_entries, None] * result[:, self.rows[block.column_entries], :]
                    local = local - np.matmul(block.column_scatter, known)
                if self._inverses is not None:
                    result[:, block.rows, :] = np.matmul(self._inverses[k].transpose(0, 2, 1), local)
                else:
                    result[:, block.rows, :] = _solve(self._diagonal[k].transpose(0, 2, 1), local)
        return result[..., 0] if single else result


def _gathered(held: dict, row_count: np.ndarray, rows: np.ndarray, steps: int, count: int) -> np.ndarray:
    """The held rows ``rows`` (E,) over the first ``count`` columns, (E, S, count), zero beyond their widths (as
    in the whole result)."""
    gathered = np.zeros((len(rows), steps, count))
    for e, row in enumerate(rows.tolist()):
        width = min(int(row_count[row]), count)
        if width:
            gathered[e, :, :width] = held[row][:, :width]
    return gathered


def _solve(matrices: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Batched ``solve(matrices (S, d, d), rhs (S, d, R))``; least-norm where a matrix is singular."""
    try:
        return np.linalg.solve(matrices, rhs)
    except np.linalg.LinAlgError:  # a singular configuration at some step
        return np.matmul(np.linalg.pinv(matrices), rhs)


def _block_triangular(rows: np.ndarray, columns: np.ndarray, shape: tuple[int, int]) -> list[_Block] | None:
    """The diagonal blocks in forward order, or None when the structure has no square triangular form."""
    m, n = shape
    if m != n or n == 0:
        return None
    pattern = sparse.csr_matrix((np.ones(len(rows)), (rows, columns)), shape=shape)
    match = maximum_bipartite_matching(pattern, perm_type="column")  # column matched to each row
    if np.any(match < 0):
        return None
    owner = np.empty(n, dtype=int)
    owner[match] = np.arange(m)  # the equation that owns each variable
    # equation r depends on equation owner[c] for every variable c in it
    dependency = owner[columns]
    keep = dependency != rows
    graph = sparse.csr_matrix((np.ones(int(keep.sum())), (rows[keep], dependency[keep])), shape=(m, m))
    count, labels = connected_components(graph, directed=True, connection="strong")
    edges = {(int(a), int(b)) for a, b in zip(labels[rows[keep]], labels[dependency[keep]]) if a != b}
    # topological order: a block after every block it depends on
    waiting = np.zeros(count, dtype=int)
    dependants: list[list[int]] = [[] for _ in range(count)]
    for block, needed in edges:
        waiting[block] += 1
        dependants[needed].append(block)
    ready = deque(int(b) for b in np.flatnonzero(waiting == 0))
    order = []
    while ready:
        block = ready.popleft()
        order.append(block)
        for other in dependants[block]:
            waiting[other] -= 1
            if waiting[other] == 0:
                ready.append(other)
    members = [[] for _ in range(count)]
    for row in range(m):
        members[labels[row]].append(row)
    row_block = labels
    column_block = labels[owner]
    local_row = np.empty(m, dtype=int)
    local_column = np.empty(n, dtype=int)
    # the entries of each block's rows and of its columns, each group in the entries' order (a stable sort once,
    # not a pass over every entry per block)
    entry_row_block, entry_column_block = row_block[rows], column_block[columns]
    by_row = _grouped(entry_row_block, count)
    by_column = _grouped(entry_column_block, count)
    blocks = []
    for label in order:
        block_rows = np.array(members[label], dtype=int)
        block_columns = match[block_rows]
        local_row[block_rows] = np.arange(len(block_rows))
        local_column[block_columns] = np.arange(len(block_rows))
        in_rows, in_columns = by_row[label], by_column[label]
        inside = entry_column_block[in_rows] == label
        diagonal = in_rows[inside]
        row_entries = in_rows[~inside]
        column_entries = in_columns[entry_row_block[in_columns] != label]
        d = len(block_rows)
        targets = local_column[columns[column_entries]]
        blocks.append(_Block(block_rows, block_columns, diagonal,
                             _scatter(local_row[rows[diagonal]] * d + local_column[columns[diagonal]], d * d).T,
                             row_entries, _scatter(local_row[rows[row_entries]], d),
                             column_entries, _scatter(targets, d), _rounds(column_entries, targets)))
    return blocks


def _rounds(entries: np.ndarray, targets: np.ndarray) -> tuple:
    """The entries (E,) in rounds, each ``(entries, targets)`` with distinct targets: round j holds the j-th
    entry (in their order) of each target."""
    seen: dict[int, int] = {}
    turn = np.empty(len(entries), dtype=int)
    for e, target in enumerate(targets.tolist()):
        turn[e] = seen.get(target, 0)
        seen[target] = turn[e] + 1
    return tuple((entries[turn == j], targets[turn == j]) for j in range(int(turn.max(initial=-1)) + 1))


def _grouped(labels: np.ndarray, count: int) -> list[np.ndarray]:
    """For each label 0..count-1, the indices (ascending) of the entries that have it."""
    order = np.argsort(labels, kind="stable")
    bounds = np.searchsorted(labels[order], np.arange(count + 1))
    return [order[bounds[k]:bounds[k + 1]] for k in range(count)]


def _scatter(local: np.ndarray, size: int) -> np.ndarray:
    """The (size, E) matrix that adds entry e into row ``local[e]``."""
    matrix = np.zeros((size, len(local)))
    matrix[local, np.arange(len(local))] = 1.0
    return matrix

