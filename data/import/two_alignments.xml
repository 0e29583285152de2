<?xml version="1.0" encoding="UTF-8"?>
<!-- Written for trackprep's tests: every coordinate is exact (a line east,
     a quarter circle to the left of R = 100 m, a line north), except the
     siding's second line, which starts 0.05 m off on purpose. -->
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2">
  <Units>
    <Metric linearUnit="meter" areaUnit="squareMeter" volumeUnit="cubicMeter" angularUnit="decimal degrees" directionUnit="decimal degrees"/>
  </Units>
  <Alignments>
    <Alignment name="Main line" length="307.07963267948966" staStart="0">
      <CoordGeom>
        <Line dir="90" length="100"><Start>0 0</Start><End>0 100</End></Line>
        <Curve rot="ccw" radius="100" length="157.07963267948966" dirStart="90" dirEnd="0"><Start>0 100</Start><Center>100 100</Center><End>100 200</End></Curve>
        <Line dir="0" length="50"><Start>100 200</Start><End>150 200</End></Line>
      </CoordGeom>
    </Alignment>
    <Alignment name="Siding" length="80" staStart="0">
      <CoordGeom>
        <Line dir="90" length="40"><Start>10 0</Start><End>10 40</End></Line>
        <Line dir="90" length="40"><Start>10.05 40</Start><End>10.05 80</End></Line>
      </CoordGeom>
    </Alignment>
  </Alignments>
</LandXML>
