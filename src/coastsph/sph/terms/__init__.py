"""Physics terms: one small inline pair function per equation of the paper.

Each function takes the quantities of one interacting pair (a, b) and returns that pair's
contribution; :mod:`coastsph.sph.interaction` sums them in one neighbour loop that visits each pair
once and adds the reaction to b.  It calls the functions with unit mass and applies m_b for a
and m_a for b, so a term must be m_b x (symmetric in a, b) x (antisymmetric vector), as all of
the paper's are.  To add a term, write a module here with an ``@njit(inline="always")`` pair
function and call it from ``sweep_column`` in :mod:`coastsph.sph.interaction`.
"""
