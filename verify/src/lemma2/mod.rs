//! Lemma 2 (in progress).
