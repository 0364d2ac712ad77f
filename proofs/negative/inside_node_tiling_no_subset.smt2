; prover: cvc5
; Negative control of inside_node_tiling (1): without "the locations lie in
; U" (S a subset of U), a set of U's cardinality need not be U: volumes alone
; do not show a tiling. Expected sat.
(set-logic ALL)
(declare-const S (Set Int))
(declare-const U (Set Int))
(assert (= (set.card S) (set.card U)))
(assert (not (= S U)))
(check-sat)
