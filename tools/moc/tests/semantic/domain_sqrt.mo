model DomainSqrt "a constant argument outside sqrt's domain"
  output Real y;
equation
  y = 1000 * sqrt(-25);
end DomainSqrt;
