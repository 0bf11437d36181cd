model DomainAcos
  output Real y;
equation
  y = acos(2);
end DomainAcos;
