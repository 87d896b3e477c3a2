//! Independent checkers of the paper's claims (in progress).
