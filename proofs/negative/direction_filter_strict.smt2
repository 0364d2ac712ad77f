; Negative control of direction_filter_and_inside_node (1): a filter with
; strict comparisons (box.hi_k > cell.hi_k) drops the direction of a point on
; the face itself, which the closed neighbour contains. Expected sat.
(set-logic QF_LIRA)
(declare-const lo1 Real) (declare-const hi1 Real) (declare-const bl1 Real) (declare-const bh1 Real)
(declare-const p1 Real) (declare-const e1 Int)
(define-fun from1 () Int (ite (< bl1 lo1) (- 1) 0))
(define-fun to1 () Int (ite (> bh1 hi1) 1 0))
(assert (and (< lo1 hi1) (<= bl1 p1 bh1)))
(assert (and (<= (- 1) e1 1) (not (= e1 0))))
(assert (ite (= e1 1) (>= p1 hi1) (<= p1 lo1)))
(assert (not (<= from1 e1 to1)))
(check-sat)
