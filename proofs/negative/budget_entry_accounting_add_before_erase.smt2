; Negative control of budget_entry_accounting (1): a split that adds the
; members to the children before erasing them from the leaf (the k entries
; not yet free) can run out of entries under the same check. Expected sat.
(set-logic QF_LIA)
(declare-const avail Int) (declare-const k Int) (declare-const need Int) (declare-const i Int)
(assert (and (>= avail 0) (>= k 1) (>= need k) (>= (+ avail k) need)))
(assert (and (>= i 0) (< i need)))
(assert (not (>= (- avail i) 1)))
(check-sat)
