; prover: cvc5
; Negative control of work_bound_marks: the paper's UpdateNbr, which leaves a
; split node it enters unmarked (it may be entered again from another
; direction). A test of a node already tested then counts without growing
; the tested set, and the count exceeds |N|. Expected sat.
(set-logic ALL)
(declare-const S (Set Int))
(declare-const N (Set Int))
(declare-const x Int)
(declare-const count Int)
(assert (= count (set.card S)))
(assert (set.subset S N))
(assert (= (set.card N) (set.card S)))
(assert (set.member x S))  ; a split node tested before, not marked: tested again
(assert (> (+ count 1) (set.card N)))
(check-sat)
