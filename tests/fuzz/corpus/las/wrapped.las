~V
 VERS.  1.2 : CWLS
 WRAP.  YES : MULTIPLE LINES PER DEPTH STEP
~W
 NULL.  -999.25 :
~C
 DEPT.M  :
 A.      :
 B.      :
 C.      :
~A
10.0
 1.0 2.0
 3.0
10.5
 4.0 -999.25 6.0
