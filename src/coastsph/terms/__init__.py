"""Physics terms: one small inline pair function per equation of the paper.

Each function takes the quantities of one interacting pair (a, b) and returns that pair's
contribution; :mod:`coastsph.interaction` sums them in one neighbour loop.  To add a term, write
a module here with an ``@njit(inline="always")`` pair function and call it from the loop.
"""
