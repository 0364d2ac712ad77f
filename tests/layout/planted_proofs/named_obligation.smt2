; planted: named in the map
(check-sat)
