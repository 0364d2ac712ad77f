; Proof obligation X3-T (proofs/octree-completeness.md, Theorem, the case
; split): y in the old leaf L, its partner y' in the leaf X, |y - y'| <= e
; (Lemma 1 with delta <= e). If X and L do not intersect, then the gap is
; exactly e along one axis k, y lies on L's face towards X, y and y' differ on
; axis k only, and the leaf M just beyond that face that contains y (an old
; location: the old shape meets it at y) also contains y': X is a neighbour of
; M. Units: e = 1, faces on the integers (Lemma 2's grid).
; Code: `detail::Octree::Update`, `Neighbour`, `UpdateNbr` (src/core/index/octree.cpp).
; Assumptions A-GRID (unit:A-GRID every leaf of the octree lies on the dyadic
; grid of the minimum edge) and A-NBR (unit:neighbour finding: all 26
; directions, neighbours of different sizes; proofs/neighbour_bits.smt2).
; Queries, each expected unsat:
;  (1) X and L disjoint => on some axis |y_k - y'_k| = 1, the other two
;      coordinates are equal, and y_k is L's face (hi or lo);
;  (2) M: lo_k(M) = y_k = hi_k(L), edge of M >= 1, y in M => y' in M
;      (written for the face hi_x; the others are the same by symmetry).
(set-logic QF_NIRA)
(declare-const y1 Real) (declare-const y2 Real) (declare-const y3 Real)
(declare-const z1 Real) (declare-const z2 Real) (declare-const z3 Real)
(declare-const l1 Int) (declare-const l2 Int) (declare-const l3 Int) (declare-const el Int)
(declare-const x1 Int) (declare-const x2 Int) (declare-const x3 Int) (declare-const ex Int)
(define-fun d1 () Real (- y1 z1))
(define-fun d2 () Real (- y2 z2))
(define-fun d3 () Real (- y3 z3))
(define-fun inL () Bool (and (<= (to_real l1) y1 (to_real (+ l1 el))) (<= (to_real l2) y2 (to_real (+ l2 el)))
                             (<= (to_real l3) y3 (to_real (+ l3 el)))))
(define-fun inX () Bool (and (<= (to_real x1) z1 (to_real (+ x1 ex))) (<= (to_real x2) z2 (to_real (+ x2 ex)))
                             (<= (to_real x3) z3 (to_real (+ x3 ex)))))
(define-fun sep1 () Bool (or (< (+ x1 ex) l1) (< (+ l1 el) x1)))
(define-fun sep2 () Bool (or (< (+ x2 ex) l2) (< (+ l2 el) x2)))
(define-fun sep3 () Bool (or (< (+ x3 ex) l3) (< (+ l3 el) x3)))
(push)
(assert (and (>= el 1) (>= ex 1) inL inX))
(assert (<= (+ (* d1 d1) (* d2 d2) (* d3 d3)) 1))
(assert (or sep1 sep2 sep3))  ; X and L do not intersect (Lemma 2's form)
(define-fun face1 () Bool (or (= y1 (to_real l1)) (= y1 (to_real (+ l1 el)))))
(define-fun face2 () Bool (or (= y2 (to_real l2)) (= y2 (to_real (+ l2 el)))))
(define-fun face3 () Bool (or (= y3 (to_real l3)) (= y3 (to_real (+ l3 el)))))
(assert (not (or (and (= (* d1 d1) 1) (= d2 0) (= d3 0) face1)
                 (and (= (* d2 d2) 1) (= d1 0) (= d3 0) face2)
                 (and (= (* d3 d3) 1) (= d1 0) (= d2 0) face3))))
(check-sat)
(pop)
(push)
(declare-const m1 Int) (declare-const m2 Int) (declare-const m3 Int) (declare-const em Int)
(assert (>= em 1))
(assert (and (= y1 (to_real m1)) (= z1 (+ y1 1)) (= z2 y2) (= z3 y3)))  ; beyond hi_x, by exactly e
(assert (and (<= (to_real m1) y1 (to_real (+ m1 em))) (<= (to_real m2) y2 (to_real (+ m2 em)))
             (<= (to_real m3) y3 (to_real (+ m3 em)))))
(assert (not (and (<= (to_real m1) z1 (to_real (+ m1 em))) (<= (to_real m2) z2 (to_real (+ m2 em)))
                  (<= (to_real m3) z3 (to_real (+ m3 em))))))
(check-sat)
(pop)
