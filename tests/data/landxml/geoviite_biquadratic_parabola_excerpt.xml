<?xml version="1.0" encoding="UTF-8"?>
<LandXML xmlns="http://www.inframodel.fi/inframodel" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
         xsi:schemaLocation="http://www.inframodel.fi/inframodel https://buildingsmart.fi/infra/schema/4.0.3/inframodel.xsd"
         date="2022-11-03" time="14:15:16" version="1.2" language="finnish" readOnly="false">
  <FeatureDictionary name="inframodel" version="4.0.3">
    <DocFileRef name="Inframodel extensions"
                location="https://buildingsmart.fi/infra/inframodel/pages/extensions.html"/>
  </FeatureDictionary>
  <Units>
    <Metric areaUnit="squareMeter" linearUnit="meter" volumeUnit="cubicMeter" temperatureUnit="celsius"
            pressureUnit="HPA" diameterUnit="meter" widthUnit="meter" heightUnit="meter"
            velocityUnit="kilometersPerHour" angularUnit="grads" directionUnit="grads"
            elevationUnit="meter"></Metric>
  </Units>
  <CoordinateSystem name="KKJ / Finland zone 2" rotationAngle="0" epsgCode="2392"/>
  <Project name="TEST_Clothoid_and_parabola" desc="Test IM - clothoid and parabola">
    <Feature code="IM_codings" source="inframodel" name="classcodings">
      <Property label="terrainCoding" value="InfraBIM"></Property>
      <Property label="infraCoding" value="InfraBIM"></Property>
    </Feature>
  </Project>
  <Application name="Geoviite Test" desc="Geoviite test data"
               manufacturer="Geoviite test" manufacturerURL="http://vayla.fi" version="1.2.3">
    <Author createdBy="Geoviite" createdByEmail="geoviite-test@geoviite-test.fi" company="Geoviite"
            companyURL="vayla.fi" timeStamp="2022-11-03T14:15:16"></Author>
  </Application>
  <Alignments name="001" desc="Test alignment" state="proposed">
    <Alignment name="Q" staStart="15338.481797">
      <CoordGeom>
        <Spiral staStart="15338.481797" length="240.000000" radiusStart="INF" radiusEnd="1201.600000" rot="ccw"
                spiType="biquadraticParabola" dirStart="342.258023" dirEnd="335.932477" name="Q141" oID="63">
          <Start>6662972.257000 2487446.679000</Start>
          <PI>6663076.915369 2487312.877559</PI>
          <End>6663114.501000 2487253.513000</End>
        </Spiral>
      </CoordGeom>
    </Alignment>
  </Alignments>
</LandXML>
