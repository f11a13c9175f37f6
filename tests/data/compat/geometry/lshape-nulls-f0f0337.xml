<?xml version='1.0' encoding='UTF-8'?>
<xml><Geometry type="BSpline" id="0"><Basis type="BSplineBasis"><KnotVector degree="1">0.0 0.0 1.0 1.0</KnotVector></Basis><coefs geoDim="2">
0.0 0.0
2.0 0.0
</coefs></Geometry><Geometry type="BSpline" id="1"><Basis type="BSplineBasis"><KnotVector degree="1">0.0 0.0 1.0 1.0</KnotVector></Basis><coefs geoDim="2">
2.0 0.0
2.0 1.0
</coefs></Geometry><Geometry type="BSpline" id="2"><Basis type="BSplineBasis"><KnotVector degree="1">0.0 0.0 1.0 1.0</KnotVector></Basis><coefs geoDim="2">
2.0 1.0
1.0 1.0
</coefs></Geometry><Geometry type="BSpline" id="3"><Basis type="BSplineBasis"><KnotVector degree="1">0.0 0.0 1.0 1.0</KnotVector></Basis><coefs geoDim="2">
1.0 1.0
1.0 2.0
</coefs></Geometry><Geometry type="BSpline" id="4"><Basis type="BSplineBasis"><KnotVector degree="1">0.0 0.0 1.0 1.0</KnotVector></Basis><coefs geoDim="2">
1.0 2.0
0.0 2.0
</coefs></Geometry><Geometry type="BSpline" id="5"><Basis type="BSplineBasis"><KnotVector degree="1">0.0 0.0 1.0 1.0</KnotVector></Basis><coefs geoDim="2">
0.0 2.0
0.0 0.0
</coefs></Geometry></xml>