; Negative control of fat_containment (1): the planted bug of
; IndexConfig::planted_fat_ignores_radius, the test on the bounds of the
; core alone (B shrunk by the radius r on every side): a point of S within
; r of the core's bounds can lie outside F. Expected sat.
(set-logic QF_LRA)
(declare-const x Real) (declare-const lob Real) (declare-const hib Real)
(declare-const lof Real) (declare-const hif Real) (declare-const r Real)
(assert (> r 0))
(assert (and (<= lob x) (<= x hib)))
(assert (and (<= lof (+ lob r)) (<= (- hib r) hif)))  ; the core's bounds inside F
(assert (not (and (<= lof x) (<= x hif))))
(check-sat)
