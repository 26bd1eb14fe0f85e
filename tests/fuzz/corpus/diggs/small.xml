<Diggs xmlns="http://diggsml.org/schemas/2.6"><measurement><MeasurementWhileDrilling><outcome><MWDResult>
<timeDomain><TimePositionList><timePositionList>2023-11-03T12:30:56 2023-11-03T12:30:57 2023-11-03T12:30:58</timePositionList></TimePositionList></timeDomain>
<results><ResultSet><parameters><PropertyParameters><properties>
<Property index="1"><propertyName>Depth</propertyName><uom>m</uom><nullValue>9999</nullValue></Property>
<Property index="2"><propertyName>RateOfPenetration</propertyName><uom>cm/min</uom></Property>
</properties></PropertyParameters></parameters>
<dataValues cs="," ts=" " decimal=".">0,0 0.03,5 9999,8</dataValues></ResultSet></results>
</MWDResult></outcome></MeasurementWhileDrilling></measurement></Diggs>
