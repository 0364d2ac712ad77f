; Negative control of fat_containment (2a): a margin that may be negative
; (a refit that shrinks the box): fl(lo_B - mu) can then lie above lo_B,
; and the shape leaves its membership box at once. Expected sat.
(set-logic QF_FP)
(declare-const lb (_ FloatingPoint 11 53))
(declare-const mu (_ FloatingPoint 11 53))
(assert (and (not (fp.isNaN lb)) (not (fp.isInfinite lb))))
(assert (and (not (fp.isNaN mu)) (not (fp.isInfinite mu))))
(assert (fp.gt (fp.sub RNE lb mu) lb))
(check-sat)
