<?xml version='1.0' encoding='UTF-8'?>
<xml><Geometry type="BSpline" id="0"><Basis type="BSplineBasis"><KnotVector degree="2">0.0 0.0 0.0 1.0 1.0 1.0</KnotVector></Basis><coefs geoDim="2">
0.0 0.0
1.0 -0.25
2.0 0.0
</coefs></Geometry><Geometry type="BSpline" id="1"><Basis type="BSplineBasis"><KnotVector degree="2">0.0 0.0 0.0 1.0 1.0 1.0</KnotVector></Basis><coefs geoDim="2">
2.0 0.0
2.25 1.0
2.0 2.0
</coefs></Geometry><Geometry type="BSpline" id="2"><Basis type="BSplineBasis"><KnotVector degree="2">0.0 0.0 0.0 1.0 1.0 1.0</KnotVector></Basis><coefs geoDim="2">
2.0 2.0
1.0 2.25
0.0 2.0
</coefs></Geometry><Geometry type="BSpline" id="3"><Basis type="BSplineBasis"><KnotVector degree="2">0.0 0.0 0.0 1.0 1.0 1.0</KnotVector></Basis><coefs geoDim="2">
0.0 2.0
-0.25 1.0
0.0 0.0
</coefs></Geometry></xml>