; Negative control of visit_marks: a mark set when a met neighbour is first
; seen, before it is processed (M2 without the add), hides a leaf that never
; receives the primitive. Expected sat.
(set-logic UF)
(declare-sort N 0)
(declare-fun marked (N) Bool)
(declare-fun old (N) Bool)
(declare-fun added (N) Bool)
(declare-fun seen (N) Bool)
(declare-fun meets (N) Bool)
(declare-fun holds (N) Bool)
(declare-fun leaf (N) Bool)
(assert (forall ((n N)) (=> (marked n) (or (old n) (added n) (seen n) (and (leaf n) (not (meets n)))))))
(assert (forall ((n N)) (=> (and (old n) (meets n)) (holds n))))
(assert (forall ((n N)) (=> (and (added n) (meets n)) (holds n))))
(declare-const x N)
(assert (and (leaf x) (marked x) (meets x) (not (holds x))))
(check-sat)
