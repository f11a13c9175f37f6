<?xml version="1" encoding="UTF-8"?>
<!-- The quarter plate with a hole, the standard IGA benchmark (e.g. Hughes, Cottrell, Bazilevs 2005):
     the square [0, 4]^2 minus the quarter disc of radius 1 at the origin, counter-clockwise.
     Segments 1-4 are the straight sides (B-splines of degree 1); segments 5 and 6 are the two halves of
     the quarter circle, each an exact rational quadratic (NURBS) with weights 1, cos(pi/8), 1, so the
     arc is split at 45 degrees (b = 6 is even; the tangent joint there is a non-convex corner, 180
     degrees). The other five corners are right angles. -->
<xml>
 <Geometry type="BSpline" id="0">
  <Basis type="BSplineBasis">
   <KnotVector degree="1">0 0 1 1</KnotVector>
  </Basis>
  <coefs geoDim="2">1 0
4 0</coefs>
 </Geometry>
 <Geometry type="BSpline" id="1">
  <Basis type="BSplineBasis">
   <KnotVector degree="1">0 0 1 1</KnotVector>
  </Basis>
  <coefs geoDim="2">4 0
4 4</coefs>
 </Geometry>
 <Geometry type="BSpline" id="2">
  <Basis type="BSplineBasis">
   <KnotVector degree="1">0 0 1 1</KnotVector>
  </Basis>
  <coefs geoDim="2">4 4
0 4</coefs>
 </Geometry>
 <Geometry type="BSpline" id="3">
  <Basis type="BSplineBasis">
   <KnotVector degree="1">0 0 1 1</KnotVector>
  </Basis>
  <coefs geoDim="2">0 4
0 1</coefs>
 </Geometry>
 <Geometry type="Nurbs" id="4">
  <Basis type="NurbsBasis">
   <Basis type="BSplineBasis">
    <KnotVector degree="2">0 0 0 1 1 1</KnotVector>
   </Basis>
   <weights>1 0.9238795325112867 1</weights>
  </Basis>
  <coefs geoDim="2">0 1
0.41421356237309515 1
0.7071067811865476 0.7071067811865476</coefs>
 </Geometry>
 <Geometry type="Nurbs" id="5">
  <Basis type="NurbsBasis">
   <Basis type="BSplineBasis">
    <KnotVector degree="2">0 0 0 1 1 1</KnotVector>
   </Basis>
   <weights>1 0.9238795325112867 1</weights>
  </Basis>
  <coefs geoDim="2">0.7071067811865476 0.7071067811865476
1 0.41421356237309515
1 0</coefs>
 </Geometry>
</xml>
