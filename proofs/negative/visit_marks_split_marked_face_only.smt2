; Negative control of visit_marks (2): a split node marked on entry but with
; only the children on the face shared with the node it was reached from
; tested (the paper's UpdateNbr, with the work bound's mark added). A met
; child off that face is never marked, and a later entry from another
; direction, which the mark skips, would have been the one to test it: the
; step fails. Expected sat.
(set-logic UF)
(declare-sort N 0)
(declare-fun marked (N) Bool)
(declare-fun meets (N) Bool)
(declare-fun leaf (N) Bool)
(declare-fun child (N N) Bool)
(declare-fun on_face (N N) Bool)
(assert (forall ((n N) (c N)) (=> (and (marked n) (not (leaf n)) (meets n) (child n c) (on_face n c)) (marked c))))
(declare-const n0 N)
(declare-const c0 N)
(assert (and (marked n0) (not (leaf n0)) (meets n0) (child n0 c0) (meets c0) (not (marked c0))))
(check-sat)
