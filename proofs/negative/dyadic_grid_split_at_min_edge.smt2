; Negative control of dyadic_grid_and_min_edge (1): a split of a cell at the
; minimum edge (m = 0, which Refine never makes) gives children of edge 1/2:
; off the grid of e, and the theorem's Lemma 2 fails for them. Expected sat.
(set-logic ALL)
(declare-const i (_ BitVec 32)) (declare-const m (_ BitVec 32)) (declare-const c (_ BitVec 32))
(define-fun E () (_ BitVec 32) (bvshl #x00000001 m))
(define-fun H () (_ BitVec 32) (bvlshr E #x00000001))
(assert (and (bvuge m #x00000000) (bvule m #x00000018) (bvule c #x00000001) (bvult (bvmul i E) #x01000000)))
(define-fun lo () (_ BitVec 32) (bvadd (bvmul i E) (bvmul c H)))
(assert (not (and (bvuge H #x00000001) (= (bvurem lo H) #x00000000) (= H (bvshl #x00000001 (bvsub m #x00000001)))
                  (= lo (bvmul (bvadd (bvmul #x00000002 i) c) H)))))
(check-sat)
