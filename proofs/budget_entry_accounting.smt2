; Proof obligation X7-E (proofs/octree-completeness.md, "The budget
; fallback", steps 1 and 2): splits and merges never lose a membership, so
; only the Add of a moving or inserted primitive can fail.
; Code: `Octree::Refine` and `TryMergeUpFrom` (src/core/index/octree.cpp),
; `Membership::Available` (src/core/index/membership.h).
; Assumption tests: unit:X7: under tight node and membership budgets every
; strategy still reports naive's pairs (Validate after every step: a lost
; membership fails invariant 1), unit:Validate sees each corruption a bug
; could leave: the octree's and the grid's self-checks can fail.
; Queries, each expected unsat (linear integer arithmetic):
;  (1) a split of a leaf with k members needing need = sum_i |mask_i| entries
;      is made only when avail + k >= need; the k entries are erased first,
;      so each of the need adds finds a free entry;
;  (2) a merge erases every entry of the eight children (E >= D, at least one
;      per distinct member) before adding at most D to the parent: every add
;      finds a free entry;
;  (3) a refused split changes no membership (the leaf keeps its k entries).
(set-logic QF_LIA)
(declare-const avail Int) (declare-const k Int) (declare-const need Int) (declare-const i Int)
(declare-const E Int) (declare-const D Int) (declare-const adds Int)
(push)
(assert (and (>= avail 0) (>= k 1) (>= need k) (>= (+ avail k) need)))   ; the split is made
(assert (and (>= i 0) (< i need)))                                         ; the i-th add
(assert (not (>= (- (+ avail k) i) 1)))                                    ; it finds no free entry
(check-sat)
(pop)
(push)
(assert (and (>= avail 0) (>= D 1) (>= E D) (>= adds 0) (<= adds D)))
(assert (and (>= i 0) (< i adds)))
(assert (not (>= (- (+ avail E) i) 1)))
(check-sat)
(pop)
(push)
(declare-const before Int) (declare-const after Int)
(assert (and (>= k 0) (= before k) (< (+ avail k) need)))                  ; refused
(assert (= after before))                                                  ; nothing is erased or added
(assert (not (= after k)))
(check-sat)
(pop)
