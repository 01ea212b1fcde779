$---------------------------------------------------------------------MDI_HEADER
[MDI_HEADER]
 FILE_TYPE     =  'dpr'
 FILE_VERSION  =  4.0
 FILE_FORMAT   =  'ASCII'
(COMMENTS)
{comment_string}
'Compact CTBA rear damper, made for ctbarig: velocity (extension positive) against force.'
$--------------------------------------------------------------------------UNITS
[UNITS]
 LENGTH  =  'mm'
 ANGLE   =  'degrees'
 FORCE   =  'newton'
 MASS    =  'kg'
 TIME    =  'second'
$--------------------------------------------------------------------------CURVE
[CURVE]
{ vel       force }
 -1000.0    -900.0
  -300.0    -420.0
  -100.0    -200.0
     0.0       0.0
   100.0     450.0
   300.0     950.0
  1000.0    1900.0
