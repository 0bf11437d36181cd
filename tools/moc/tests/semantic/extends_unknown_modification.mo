model Mount
  parameter Real c = 1;
end Mount;
model B5
  extends Mount(doesNotExist = 3);
  Real x;
equation
  x = c;
end B5;
