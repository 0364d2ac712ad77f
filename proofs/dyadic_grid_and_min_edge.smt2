; Proof obligation X3-G (proofs/octree-completeness.md, "The split rule is not
; in the argument" and "Choosing the minimum edge"): the hypotheses of the
; theorem hold for every tiling the split rule, the budget and the monitor's
; choice of edge can make: every leaf is a dyadic cell of edge >= e with its
; faces on origin + e Z, and delta <= e within the speed bound.
; Code: `Octree::Split`, `Refine` (src/core/index/octree.cpp),
; `DeriveSafetyBudget` (src/core/monitor/safety.cpp), `Monitor::Create`.
; Assumptions A-GRID (unit:A-GRID every leaf of the octree lies on the dyadic
; grid of the minimum edge), A-EDGE (unit:safety budget follows
; docs/safety-buffer.md; unit:X7: a node budget too small for the speed's
; minimum edge coarsens the edge, reports stay naive's).
; Queries, each expected unsat:
;  (1) a split of a cell [i E, (i+1) E) with E = 2^m, 1 <= m <= 24 (in minimum
;      edges; Refine splits only above the minimum size) gives children of
;      edge E/2 = 2^(m-1) >= 1 whose low faces (2i + c) E/2 are multiples of
;      their edge: dyadic cells on the grid again;
;  (2) the edge loop `while (edge/2 >= max_step) edge /= 2` keeps
;      edge >= max_step (started from root >= max_step); the coarsened edge
;      e = 2^j e0 (j >= 0) is >= e0; so delta <= v T = max_step <= e.
(set-logic ALL)
(push)
(declare-const i (_ BitVec 32)) (declare-const m (_ BitVec 32)) (declare-const c (_ BitVec 32))
(define-fun E () (_ BitVec 32) (bvshl #x00000001 m))
(define-fun H () (_ BitVec 32) (bvlshr E #x00000001))
(assert (and (bvuge m #x00000001) (bvule m #x00000018) (bvule c #x00000001) (bvult (bvmul i E) #x01000000)))
(define-fun lo () (_ BitVec 32) (bvadd (bvmul i E) (bvmul c H)))
(assert (not (and (bvuge H #x00000001) (= (bvurem lo H) #x00000000) (= H (bvshl #x00000001 (bvsub m #x00000001)))
                  (= lo (bvmul (bvadd (bvmul #x00000002 i) c) H)))))
(check-sat)
(pop)
(push)
(declare-const edge Real) (declare-const ms Real) (declare-const e0 Real) (declare-const p Real)
(declare-const e Real) (declare-const v Real) (declare-const T Real) (declare-const delta Real)
(assert (and (> ms 0) (>= edge ms)))
(assert (not (=> (>= (* edge (/ 1 2)) ms) (>= (* edge (/ 1 2)) ms))))   ; the loop step keeps edge >= ms
(check-sat)
(pop)
(push)
(declare-const ms Real) (declare-const e0 Real) (declare-const p Real)
(declare-const e Real) (declare-const v Real) (declare-const T Real) (declare-const delta Real)
(assert (and (> v 0) (> T 0) (= ms (* v T)) (>= e0 ms) (>= p 1) (= e (* p e0)) (<= delta (* v T)) (> e0 0)))
(assert (> delta e))
(check-sat)
(pop)
